"""A Pade-type step (producer ``pade``) from its record's ``rational_step``, ``Q(dt F) y_{n+1} =
P(dt F) y_n + loads``, by stages: one per real factor of ``Q`` (a complex-conjugate pair of
roots or a real root), each one complex (or real) ``N x N`` solve with ``M + theta dt C +
theta**2 dt**2 K``. The stages are methods of :class:`postint.numeric.direct.solver.DirectSolver`
(this class is its base); the roots come from the exact coefficients evaluated at the
parameters."""

from __future__ import annotations

import numpy as np

from postint.numeric import method_facts
from postint.numeric.direct.checks import _number
from postint.numeric.direct.rows import _axpy


def _record_rational_step(method, name: str) -> dict | None:
    """The derived record's ``rational_step`` (producer ``pade``: the step as ``Q(Z) y_{n+1} =
    P(Z) y_n + loads`` with exact ``p``, ``q`` and load rows, written for a solver that factors
    ``Q`` itself) of a method given by name or kernel module; ``None`` for any other method or
    one without a record (a start-up step's matrix form)."""
    if not (isinstance(method, str) or hasattr(method, "__file__")):
        return None
    try:
        rec = method_facts.record(name)
    except ValueError:
        return None
    return rec.get("rational_step")


def _real_factors(c, name: str) -> tuple:
    """The roots of the real polynomial ``sum_i c_i x**i`` (trailing zero coefficients dropped):
    ``(pairs, reals)``, one root ``z`` with ``Im z > 0`` per conjugate pair, each polished by
    three Newton steps."""
    c = np.asarray(c, dtype=float)
    deg = len(c) - 1
    while deg > 0 and c[deg] == 0.0:
        deg -= 1
    c = c[: deg + 1]
    if deg == 0:
        return [], []
    dc = c[1:] * np.arange(1, deg + 1)
    roots = []
    for z in np.roots(c[::-1]):
        z = complex(z)
        for _ in range(3):
            z -= np.polyval(c[::-1], z) / np.polyval(dc[::-1], z)
        roots.append(z)
    tol = 1e-10 * max(abs(z) for z in roots)
    pairs = sorted((z for z in roots if z.imag > tol), key=lambda z: (z.real, z.imag))
    reals = sorted(z.real for z in roots if abs(z.imag) <= tol)
    if 2 * len(pairs) + len(reals) != deg:
        raise ValueError(f"method {name!r}: the roots {roots} of its rational step do not split into conjugate "
                         "pairs and real ones")
    return pairs, reals


class _RationalStages:
    """The stages of a rational step, for :class:`~postint.numeric.direct.solver.DirectSolver`
    (which provides ``_factor``, ``_label``, ``_add_product``, the parameters and the buffers)."""

    def _rational_block(self, rs: dict) -> dict:
        """The step ``Q(Z) y_{n+1} = P(Z) y_n + sum_{j<M} Z**j l_j`` (``Z = dt F``; the record's
        ``rational_step``) as a product of stages, one per real factor ``D_k`` of ``Q`` (a
        quadratic for each pair of complex roots ``z, conj(z)``, linear for a real root):

            x_{s+1} = y_n,   x_k = (N_k/D_k)(Z) x_{k+1} + D_k(Z)^-1 lam_k(Z),   y_{n+1} = (kappa/q_M) x_1,

        ``P = kappa prod N_k`` (``N_k`` monic of degree <= that of ``D_k``; for ``[M/M]``
        ``N_k(Z) = D_k(-Z)``: each stage is all-pass on the imaginary axis, so no stage amplifies
        rounding), and the load polynomials ``lam_k`` (degree below ``D_k``'s) solve
        ``sum_k lam_k prod_{j<k} N_j prod_{j>k} D_j = L/kappa`` (a linear system of order M).
        A stage ``c x + D^-1 ((rho0 + rho1 Z) x + c0 + Z c1)`` is one solve: for a quadratic
        ``D^-1 a + Z D^-1 b = Im((Z - z)^-1 (a + z b))/Im z`` (real ``a``, ``b``), and in the
        scaled state ``(u, w = dt v)`` with ``theta = 1/z`` that is ``M + theta dt C + theta**2
        dt**2 K`` (complex), with no ``M^-1``: ``[M/M]`` costs ``M/2`` complex solves a step for
        even ``M``, one real more for odd ``M``. The roots are those of ``P`` and ``Q`` with the
        exact coefficients evaluated at the parameters, polished by Newton's method."""
        p = np.array([_number(t, self.values) for t in rs["p"]])
        q = np.array([_number(t, self.values) for t in rs["q"]])
        d = np.array([[_number(t, self.values) for t in row] for row in rs["load"]])
        m = len(q) - 1
        if q[m] == 0.0 or len(p) > m + 1:
            raise ValueError(f"method {self.name!r}: its rational step is not [L/M] with L <= M = {m}")
        if d.shape[0] > m and np.any(d[m:] != 0.0):
            raise ValueError(f"method {self.name!r}: a load term of degree M in Z (a load term of the step's "
                             "polynomial part, which the stages do not have)")
        d = d[:m]
        q_pairs, q_reals = _real_factors(q, self.name)
        stages = [{"z": z, "quadratic": True, "D": np.array([abs(z) ** 2, -2 * z.real, 1.0]), "roots": []}
                  for z in q_pairs]
        stages += [{"z": x, "quadratic": False, "D": np.array([-x, 1.0]), "roots": []} for x in q_reals]
        p_pairs, p_reals = _real_factors(p, self.name)
        kappa = p[2 * len(p_pairs) + len(p_reals)]
        # P's factors into the stages: a complex pair to a quadratic stage, each root next to -z
        # (the all-pass pairing of [M/M], where P(Z) = Q(-Z))
        free = [s for s in stages if s["quadratic"]]
        for zeta in p_pairs:
            if not free:
                raise ValueError(f"method {self.name!r}: P has more complex pairs than Q")
            best = min(free, key=lambda s: abs(zeta + np.conj(s["z"])))
            best["roots"].append(("pair", zeta))
            free.remove(best)
        for x in p_reals:
            room = [s for s in stages if len(s["D"]) - 1 - sum(2 if k == "pair" else 1 for k, _ in s["roots"]) >= 1]
            best = min(room, key=lambda s: abs(x + complex(s["z"]).real))
            best["roots"].append(("real", x))
        for s in stages:
            N = np.array([1.0])
            for kind, r in s["roots"]:
                N = np.convolve(N, np.array([abs(r) ** 2, -2 * r.real, 1.0]) if kind == "pair" else np.array([-r, 1.0]))
            s["N"] = N
            k = len(s["D"]) - 1
            full = np.zeros(k + 1)
            full[:len(N)] = N
            s["c"] = full[k]
            s["rho"] = full - s["c"] * s["D"]  # degree < k
        # the load polynomials: one column per coefficient of each lam_k
        cols = []
        for k, s in enumerate(stages):
            A = np.array([1.0])
            for j, t in enumerate(stages):
                A = np.convolve(A, t["N"] if j < k else (t["D"] if j > k else np.array([1.0])))
            for power in range(len(s["D"]) - 1):
                col = np.zeros(m)
                shifted = np.concatenate([np.zeros(power), A])
                col[:min(m, len(shifted))] = shifted[:m]
                cols.append(col)
        T = np.linalg.solve(np.column_stack(cols), d / kappa)  # rows: (stage, power), columns: samples
        h2 = self.dt * self.dt
        out, row = [], 0
        for s in stages:
            z = s["z"]
            th = 1.0 / z
            triple = (1.0, th, th * th)
            label = self._label(triple)
            if s["quadratic"]:
                sigma = s["rho"][0] + z * s["rho"][1]
                load = h2 * (T[row] + z * T[row + 1])  # c0 + z c1, per sample (times M^-1 in s2)
                row += 2
                label = label.replace("effective matrix", "complex effective matrix")
            else:
                sigma = s["rho"][0]
                load = h2 * T[row]
                row += 1
            c = float(s["c"])
            out.append({
                "quadratic": s["quadratic"], "z": z, "c": c,
                "factor": self._factor(triple, label),
                # E delta = kx dt**2 K x_u + mw M x_w + sum_i load_i p_i
                "kx": th**3 * sigma, "mw": -th * th * sigma,
                "load": -th * th * load, "has_load": bool(np.any(load != 0.0)),
                "load2": np.column_stack([np.real(-th * th * load), np.imag(-th * th * load)]),
                # the new x_u = cu x_u + k Im(delta) (quadratic) or cu x_u + delta (linear)
                "cu": c - (th * sigma).imag / z.imag if s["quadratic"] else c - float(np.real(th * sigma)),
                "k": 1.0 / z.imag if s["quadratic"] else 1.0,
            })
        return {"kind": "rational", "unknowns": list(self.form["unknowns"][:2]), "rows": [], "shift": {},
                "stages": out, "scale": float(kappa / q[m])}

    def _rational_step(self, b: dict, z: dict, P, out: dict) -> None:
        """One step of a :meth:`_rational_block` into ``out`` (the new ``u``, ``w``).

        A stage's solve ``(Z - z) y = sigma x + loads`` is taken for the part ``delta`` of
        ``y = (-theta sigma x_u + delta, z delta)`` that is not the stiff limit's: ``E delta =
        theta**2 sigma (theta dt**2 K x_u - M x_w) - theta**2 dt**2 sum_i e_i p_i`` (``delta`` is
        ``O(Z)`` where ``y`` is ``O(1)``, so its rounding is that much smaller)."""
        uk, wk = self.form["knowns"][:2]
        x0, x1 = b["unknowns"]
        n = self.n
        a, tmp = self._rhs_buf[0], self._tmp
        xu, xw = self._stage_x
        np.copyto(xu, z[uk])
        np.copyto(xw, z[wk])
        rhs, ctmp = self._cbuf, self._cbuf2
        for s in reversed(b["stages"]):  # the last stage first: x_{s+1} = y_n
            if s["quadratic"]:
                # E delta = kx K x_u + mw M x_w + loads (complex coefficients on real products)
                a.fill(0.0)
                self._add_product("K", xu, a, tmp)
                np.multiply(a, s["kx"], out=rhs)
                a.fill(0.0)
                self._add_product("M", xw, a, tmp)
                np.multiply(a, s["mw"], out=ctmp)
                np.add(rhs, ctmp, out=rhs)
                if s["has_load"]:
                    np.dot(P.T, s["load2"], out=ctmp.view(np.float64).reshape(n, 2))
                    np.add(rhs, ctmp, out=rhs)
                delta = s["factor"].solve(rhs)
                # x <- (c x_u + (-Im(theta sigma) x_u + Im delta)/Im z, c x_w + Im(z delta)/Im z)
                np.multiply(delta, s["z"], out=ctmp)
                np.multiply(xw, s["c"], out=xw)
                _axpy(xw, s["k"], ctmp.imag, tmp)
                np.multiply(xu, s["cu"], out=xu)
                _axpy(xu, s["k"], delta.imag, tmp)
            else:
                r = self._stage_r
                if s["has_load"]:
                    np.dot(np.real(s["load"]), P, out=r)
                else:
                    r.fill(0.0)
                self._add_product("K", xu, a.fill(0.0) or a, tmp)
                _axpy(r, float(np.real(s["kx"])), a, tmp)
                a.fill(0.0)
                self._add_product("M", xw, a, tmp)
                _axpy(r, float(np.real(s["mw"])), a, tmp)
                delta = s["factor"].solve(r)
                # x <- ((c - theta sigma) x_u + delta, c x_w + z delta)
                np.multiply(xw, s["c"], out=xw)
                _axpy(xw, float(np.real(s["z"])), delta, tmp)
                np.multiply(xu, s["cu"], out=xu)
                _axpy(xu, 1.0, delta, tmp)
        np.multiply(xu, b["scale"], out=out[x0])
        np.multiply(xw, b["scale"], out=out[x1])
        z[x0], z[x1] = out[x0], out[x1]
