"""The step recursion ``y_{n+1} = A y_n + B r_n`` (eq. 10) in Python floats, in the order the
kernels document (the reference the kernels' ``integrate`` is compared with bit for bit)."""

from __future__ import annotations

import numpy as np


def recursion(A, B, r, y0, documented=True, steps=None):
    """y_{n+1} = A y_n + B r_n in Python floats; r has shape (n, S); returns u, v.
    ``steps``: per step its own (A, B) (a method's start-up), instead of A, B."""
    a, b = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    N, S_ = b.shape
    y = [float(x) for x in y0]
    us, vs = [y[0]], [y[1]]
    for i, rn in enumerate(np.asarray(r, dtype=float).tolist()):
        if steps is not None:
            a, b = (np.asarray(x, dtype=float) for x in steps[i])
        if documented:
            lk = [b[k, 0] * rn[0] for k in range(N)]
            for j in range(1, S_):
                lk = [lk[k] + b[k, j] * rn[j] for k in range(N)]
            yn = []
            for k in range(N):
                s_ = a[k, 0] * y[0] + a[k, 1] * y[1]
                for c in range(2, N):
                    s_ = s_ + a[k, c] * y[c]
                yn.append(s_ + lk[k])
        else:
            yn = [sum(a[k, c] * y[c] for c in range(N)) + sum(b[k, j] * rn[j] for j in range(S_)) for k in range(N)]
        y = yn
        us.append(y[0])
        vs.append(y[1])
    return np.array(us), np.array(vs)
