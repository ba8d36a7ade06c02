"""The right-hand sides of a step: the rows of the matrix form as float coefficients of
``M``, ``dt C``, ``dt**2 K`` and the loads, and the in-place vector combinations they need."""

from __future__ import annotations

import numpy as np

from postint.numeric.direct.checks import _number

MATRICES = ("M", "C", "K")


class _Row:
    """One right-hand side, ``sum over M, dt C, dt**2 K of matrix @ (combination of states)
    + sum_i w_i p_i``: its coefficients and load weights as floats."""

    def __init__(self, row: dict, values: dict, dt: float):
        self.terms = {m: [] for m in MATRICES}  # matrix -> [(var, coefficient)]
        self.triples = {}  # var -> (a, b, c)
        for var, triple in sorted(row["rhs"].items()):
            t = tuple(_number(text, values) for text in triple)
            if any(t):
                self.triples[var] = t
            for m, c in zip(MATRICES, t):
                if c != 0.0:
                    self.terms[m].append((var, c))
        self.load = np.array([_number(t, values) for t in row["load"]]) * dt * dt
        self.has_load = bool(np.any(self.load != 0.0))
        self.operators = None  # [(var, a M + b dt C + c dt**2 K)] when that is cheaper

    def replaced(self, triples: dict) -> _Row:
        """The same loads with other coefficients ``{var: (a, b, c)}``."""
        out = object.__new__(_Row)
        out.triples = {k: t for k, t in triples.items() if any(t)}
        out.terms = {m: [(k, t[i]) for k, t in sorted(out.triples.items()) if t[i] != 0.0] for i, m in enumerate(MATRICES)}
        out.load, out.has_load, out.operators = self.load, self.has_load, None
        return out


def _grouped(terms: list) -> list:
    """``[(coefficient, [vars])]``: terms with equal coefficients summed before scaling."""
    groups: dict = {}
    for var, c in terms:
        groups.setdefault(c, []).append(var)
    return sorted(groups.items(), key=lambda g: (g[0] != 1.0, g[0]))


def _combination(out: np.ndarray, groups: list, z: dict, tmp: np.ndarray) -> np.ndarray:
    """``out = sum_g c_g sum_{x in g} x`` for ``groups = [(c_g, [names])]``, by ufuncs in
    place, in as few passes over the vectors as the groups allow."""
    ref = None  # the value so far is the array ``ref`` itself (not copied into out yet)
    have = False
    for c, names in groups:
        if len(names) == 1 and c in (1.0, -1.0):
            g = z[names[0]]
            if not have:
                if c == 1.0:
                    ref = g
                else:
                    np.negative(g, out=out)
                have = True
                continue
            (np.add if c == 1.0 else np.subtract)(out if ref is None else ref, g, out=out)
            ref = None
            continue
        target = tmp if have else out
        if len(names) == 1:
            np.multiply(z[names[0]], c, out=target)
        else:
            np.add(z[names[0]], z[names[1]], out=target)
            for name in names[2:]:
                np.add(target, z[name], out=target)
            if c != 1.0:
                np.multiply(target, c, out=target)
        if have:
            np.add(out if ref is None else ref, tmp, out=out)
            ref = None
        have = True
    if ref is not None:
        np.copyto(out, ref)
    return out


def _cancelled(t: tuple, pi, E: tuple, m: int) -> tuple:
    """``t - pi E`` with entry ``m`` exactly 0, and any other entry that cancels to rounding
    (the exact coefficients are rationals: such an entry is 0 exactly) set to 0 too."""
    out = []
    for k in range(3):
        x = t[k] - pi * E[k]
        if k == m or abs(x) <= 8 * np.finfo(float).eps * max(abs(t[k]), abs(pi * E[k])):
            x = 0.0 * x
        out.append(x)
    return tuple(out)


def _axpy(y: np.ndarray, a: float, x: np.ndarray, tmp: np.ndarray) -> None:
    """``y += a x`` in place by numpy ufuncs (not BLAS: a threaded level-1 BLAS call costs
    more in thread start-up than the work on a busy machine)."""
    if a == 1.0:
        np.add(y, x, out=y)
    else:
        np.multiply(x, a, out=tmp)
        np.add(y, tmp, out=y)
