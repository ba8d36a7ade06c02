"""A numeric search (not a proof) over quadrature rules with nonnegative weights: which orders have
unconditionally stable members at all."""

from __future__ import annotations

import sympy as sp

from postint.design.families.analysis import characteristic
from postint.design.families.moments import INTERPOLANTS, W, exact_m, exact_nu, general_family


def positive_search(interp: str, orders=(3, 4, 5), samples: int = 400, seed: int = 0) -> dict:
    """A numeric search (not a proof) over rules with nonnegative weights and nodes in [0, 1].

    For each order ``k``: random D rules (D moments ``nu_j`` exact for ``j <= k - 2``) and V rules
    (``m_j`` exact for ``j <= k - 1``), each on ``k + 2`` random nodes with the weights of the
    constrained moments solved and the rest random, kept when every weight is >= 0; the general
    family's characteristic polynomial is evaluated in floats on ``w`` in ``[1e-4, 1e8]`` and a
    member counts as stable when ``rho <= 1 + 1e-9`` there. Deterministic (fixed seed).
    """
    import numpy as np

    g = general_family(interp)
    nu, m = g["nu"], g["m"]
    params = [*nu[1:], *m[1:]]
    cs = characteristic(g["A"])
    f = sp.lambdify([W, *params], list(cs), modules="numpy")
    top = INTERPOLANTS[interp][1]
    rng = np.random.default_rng(seed)
    w = np.logspace(-4, 8, 3000)

    def measure(kernel, fixed, n_nodes):
        for _ in range(10000):
            c = rng.uniform(0, 1, n_nodes)
            free_w = rng.uniform(0, 1, n_nodes - len(fixed)) * rng.uniform(0, 0.3)
            V = np.array([[kernel(x) * x**j for x in c] for j in range(len(fixed))])
            rhs = np.array(fixed, dtype=float) - V[:, len(fixed):] @ free_w
            try:
                w_fixed = np.linalg.solve(V[:, :len(fixed)], rhs)
            except np.linalg.LinAlgError:
                continue
            weights = np.concatenate([w_fixed, free_w])
            if (weights >= 0).all():
                return [float(np.sum(weights * kernel(c) * c**j)) for j in range(top + 1)]
        raise RuntimeError("no positive rule found")

    out = {}
    for k in orders:
        stable = dissipative = 0
        for _ in range(samples):
            nu_v = measure(lambda x: 1 - x, [float(exact_nu(j)) for j in range(max(k - 1, 1))], k + 2)
            m_v = measure(lambda x: 1 + 0 * x, [float(exact_m(j)) for j in range(k)], k + 2)
            c2, c1, c0 = (np.broadcast_to(np.asarray(v, dtype=float), w.shape) for v in f(w, *nu_v[1:], *m_v[1:]))
            if (c2 <= 0).any():
                continue
            disc = np.sqrt((c1 * c1 - 4 * c2 * c0).astype(complex))
            radius = np.maximum(abs((-c1 + disc) / (2 * c2)), abs((-c1 - disc) / (2 * c2)))
            if radius.max() <= 1 + 1e-9:
                stable += 1
                dissipative += bool((c0 / c2).min() < 1 - 1e-9)
        out[str(k)] = {"samples": samples, "stable": stable, "stable_and_dissipative": dissipative}
    return out
