"""The stepping solver: :class:`DirectSolver` factors a method's effective matrices once and
takes the steps of its matrix form (right-hand sides, solves, substitutions)."""

from __future__ import annotations

import math
import time

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

try:  # y += A @ x without a temporary (scipy's own CSR kernel); else the public product
    from scipy.sparse._sparsetools import csr_matvec as _csr_matvec
except ImportError:  # pragma: no cover - a scipy without it
    _csr_matvec = None


from postint.numeric import method_facts
from postint.numeric.direct.checks import (
    _asymmetry,
    _check_mass,
    _check_step,
    _diagonal,
    _is_sparse,
    _matrix,
    _max_abs,
    _method,
    _number,
    _symmetric,
    method_parameters,
)
from postint.numeric.direct.factors import _Factor
from postint.numeric.direct.loads import _Loads, _Progress, _recorder
from postint.numeric.direct.rational import _RationalStages, _record_rational_step
from postint.numeric.direct.rows import MATRICES, _axpy, _cancelled, _combination, _grouped, _Row
from postint.numeric.kernels import vector as _vector


class _Form:
    """A matrix form as a method (a start-up step's, for :class:`DirectSolver`)."""

    def __init__(self, name: str, form: dict):
        self.__name__, self.MATRIX_FORM = name, form


class DirectSolver(_RationalStages):
    """``M u'' + C u' + K u = p(t)`` with one method and step, every matrix factored once.

    Parameters as for :func:`solve_direct`; ``coupled=True`` solves a coupled
    block (PI3's) as one sparse system of all its unknowns instead of by its
    first-order factors. ``factor_seconds`` is the time the factorisations took.
    """

    def __init__(self, M, K, *, C=None, dt: float, method="pi3", coupled: bool = False, _check: bool = True, **params):
        dt, _ = _check_step(dt, 0)
        self.name, form = _method(method)
        self.form = form
        Mx = _matrix("M", M)
        n = Mx.shape[0]
        Kx = _matrix("K", K, n)
        Cx = _matrix("C", C, n) if C is not None else None
        sparse = any(_is_sparse(X) for X in (Mx, Kx, Cx) if X is not None)
        if sparse:
            Mx, Kx = scipy.sparse.csr_matrix(Mx), scipy.sparse.csr_matrix(Kx)
            Cx = scipy.sparse.csr_matrix(Cx) if Cx is not None else None
        _check_mass(Mx)
        self.n, self.dt, self.sparse = n, dt, sparse
        self.values = method_parameters(self.name, form, params)
        self.params = {k: float(v) for k, v in self.values.items()}
        for text in form["solve"]["nonzero"]:
            if _number(text, self.values) == 0.0:
                raise ValueError(
                    f"method {self.name!r} at {self.params}: its matrix form divides by {text} = 0 there "
                    "(the step's structure changes at this parameter value)"
                )
        # the scaled matrices M, dt C, dt**2 K; a diagonal one kept as its diagonal
        self.mats = {"M": Mx, "C": None if Cx is None else dt * Cx, "K": dt * dt * Kx}
        self.diag = {k: (None if X is None else _diagonal(X)) for k, X in self.mats.items()}
        self.symmetric = _symmetric(Kx) and (Cx is None or _symmetric(Cx))
        self.states = tuple(form["states"])
        self.samples = np.array([_number(c, self.values) for c in form["samples"]])
        self.scale = {k: int(v) for k, v in form["scale"].items()}
        t0 = time.perf_counter()
        self._factors: dict = {}
        rational = None if coupled else _record_rational_step(method, self.name)
        if rational is not None:
            # a Pade-type step Q(dt F) y_{n+1} = P(dt F) y_n + loads: its first-order factors
            self.blocks = [self._rational_block(rational)]
            self.eliminated = {}
        else:
            self.blocks = [self._block(b, coupled) for b in form["solve"]["blocks"]]
            self.eliminated = {
                k: [(var, _number(c, self.values)) for var, c in sorted(expr.items())]
                for k, expr in form["solve"]["eliminated"].items()
            }
        self.mass = None
        if "a" in self.states:  # the initial acceleration from equilibrium at t = 0
            self.mass = self._factor((1.0, 0.0, 0.0), "mass matrix M")
        # a multistep method's start-up steps: their own matrix forms, on the same states
        self.startup = []
        for entry in form.get("startup", ()):
            holder = _Form(self.name, {**entry, "parameters": form.get("parameters", []),
                                       "reparametrisations": form.get("reparametrisations", [])})
            sub = DirectSolver(M, K, C=C, dt=dt, method=holder, coupled=coupled, _check=False, **params)
            self.startup.append((sub, int(entry["steps"])))
        self.factor_seconds = time.perf_counter() - t0
        if _check:
            self._check_stiffness(Kx)
            self._check_stability()

    # -- matrices and factors

    def combination(self, triple, dtype=float):
        """``a M + b dt C + c dt**2 K`` (sparse CSC or dense)."""
        a, b, c = triple
        out = a * self.mats["M"]
        if b != 0 and self.mats["C"] is not None:
            out = out + b * self.mats["C"]
        if c != 0:
            out = out + c * self.mats["K"]
        if self.sparse:
            return scipy.sparse.csc_matrix(out, dtype=dtype)
        return np.asarray(out, dtype=dtype)

    def _factor(self, triple, label: str):
        key = tuple(complex(x) for x in triple)
        if key not in self._factors:
            is_complex = any(isinstance(x, complex) and x.imag != 0 for x in triple)
            A = self.combination(triple, complex if is_complex else float)
            # a complex a M + b dt C + c dt**2 K is symmetric, with a positive definite Hermitian
            # part when Re a, Re b, Re c >= 0 (PI3's theta: 1/4 and Re theta**2 = 1/24)
            symmetric = self.symmetric and all(complex(x).real >= 0 for x in triple)
            self._factors[key] = _Factor(A, label, symmetric)
        return self._factors[key]

    def _label(self, triple) -> str:
        a, b, c = (f"{x:.6g}" for x in triple)
        return f"effective matrix {a} M + {b} dt C + {c} dt**2 K of method {self.name!r} at dt = {self.dt!r}"

    def _operator_cost(self, t) -> int:
        """Numbers read by one product with ``a M + b dt C + c dt**2 K`` (``t = (a, b, c)``)."""
        used = [m for c, m in zip(t, MATRICES) if c != 0 and self.mats[m] is not None]
        if used and all(self.diag[m] is not None for m in used):
            return self.n
        return sum(self._nnz(m) for m in used)

    def _predictor(self, row: _Row, E: tuple, allowed) -> tuple:
        """Shift the unknown by ``sum pi_y y`` where that makes the right-hand side cheaper:
        ``E (x - sum pi_y y) = sum (O_y - pi_y E) y + loads``, ``pi_y`` cancelling one of
        ``O_y``'s matrices (exactly: the entry is set to 0; entries that cancel to rounding
        with it as well). Only for states ``y`` with ``allowed(y)``: a scale power no lower
        than the unknown's (``dt v`` is about ``omega dt`` times ``u``), so that the shift is
        no larger than the unknown and adds no round-off beyond its own. Returns ``(new
        triples, {y: pi_y})``."""
        triples, shift = {}, {}
        for var, t in row.triples.items():
            best = (self._operator_cost(t), 0.0, t)
            if allowed(var):
                for m in range(3):
                    if E[m] != 0 and t[m] != 0:
                        pi = t[m] / E[m]
                        t2 = _cancelled(t, pi, E, m)
                        cost = self._operator_cost(t2) + 2 * self.n  # the shift's passes
                        if cost < best[0]:
                            best = (cost, pi, t2)
            triples[var] = best[2]
            if best[1] != 0.0:
                shift[var] = best[1]
        return triples, shift

    def _scale_of(self, name: str):
        return self.scale.get(name)

    def _block(self, b: dict, coupled: bool) -> dict:
        kind = b["kind"]
        raw = [_Row(r, self.values, self.dt) for r in b["rhs"]]
        rows = [self._prepare(r) for r in raw]
        out = {"kind": kind, "unknowns": list(b["unknowns"]), "rows": rows, "shift": {}}
        if kind == "factor":
            triple = tuple(_number(t, self.values) for t in b["matrix"])
            label = "mass matrix M" if triple[1] == triple[2] == 0 else self._label(triple)
            E = (1.0, triple[1] / triple[0], triple[2] / triple[0]) if triple[0] else triple
            out["factor"] = self._factor(E, label)
            if triple[0] not in (0.0, 1.0):  # E/a z = rhs/a: the row scaled instead of the solution
                a = triple[0]
                raw[0] = raw[0].replaced({v: tuple(c / a for c in t) for v, t in raw[0].triples.items()})
                raw[0].load = raw[0].load / a
                raw[0].has_load = bool(np.any(raw[0].load != 0.0))
            sz = self._scale_of(b["unknowns"][0])
            allowed = lambda y: sz is not None and self._scale_of(y) is not None and self._scale_of(y) >= sz  # noqa: E731
            triples, shift = self._predictor(raw[0], E, allowed)
            out["rows"] = [self._prepare(raw[0].replaced(triples) if shift else raw[0])]
            out["shift"] = shift  # z = x + sum pi y, E x = the cheaper right-hand side
        elif kind == "first_order":
            t = [_number(x, self.values) for x in b["theta"]]
            out["complex"] = b["roots"] == "complex_pair"
            if coupled:
                return self._coupled_first_order(b, out)
            if out["complex"]:
                th = complex(t[0], t[1])
                out["theta"] = th
                out["factor"] = self._factor((1.0, th, th * th), self._label((1.0, th, th * th)).replace(
                    "effective matrix", "complex effective matrix"))
                # the complex right-hand side rho1 + i rho2, per state a complex triple
                zero = (0.0, 0.0, 0.0)
                both = {v: tuple(complex(a, c) for a, c in zip(raw[0].triples.get(v, zero), raw[1].triples.get(v, zero)))
                        for v in set(raw[0].triples) | set(raw[1].triples)}
                s1 = self._scale_of(b["unknowns"][1])
                shift, new = {}, {}
                for var, tc in both.items():
                    E = (1.0, th, th * th)
                    # an interleaved complex operator holds two numbers per entry of its pattern
                    best = (2 * self._operator_cost(tuple(abs(x) for x in tc)), 0.0, tc)
                    if s1 is not None and self._scale_of(var) is not None and self._scale_of(var) >= s1:
                        for m in range(3):
                            if tc[m] != 0:
                                pi = tc[m] / E[m]
                                t2 = _cancelled(tc, pi, E, m)
                                cost = 2 * self._operator_cost(tuple(abs(x) for x in t2)) + 4 * self.n
                                if cost < best[0]:
                                    best = (cost, pi, t2)
                    new[var] = best[2]
                    if best[1] != 0.0:
                        shift[var] = best[1]
                out["shift"] = shift
                out["crow"] = self._complex_row(new, raw[0].load, raw[1].load)
            else:
                out["theta"] = tuple(t)
                out["factors"] = [self._factor((1.0, x, x * x), self._label((1.0, x, x * x))) for x in t]
        else:
            out["factor"] = self._coupled_factor([[tuple(_number(x, self.values) for x in tr) for tr in row] for row in b["matrix"]])
        return out

    def _complex_row(self, triples: dict, load_re: np.ndarray, load_im: np.ndarray) -> dict:
        """A complex right-hand side ``sum (a M + b dt C + c dt**2 K) y + loads`` with complex
        ``(a, b, c)``, as real operators whose output rows interleave the real and imaginary
        parts: they accumulate straight into the complex vector's memory."""
        ops = []
        for var, t in sorted(triples.items()):
            re = self.combination(tuple(x.real for x in t))
            im = self.combination(tuple(x.imag for x in t))
            if self.sparse:
                A = scipy.sparse.kron(re, np.array([[1.0], [0.0]])) + scipy.sparse.kron(im, np.array([[0.0], [1.0]]))
                A = scipy.sparse.csr_matrix(A)
                A.eliminate_zeros()
            else:
                A = np.empty((2 * self.n, self.n))
                A[0::2], A[1::2] = re, im
            ops.append((var, A))
        W = np.column_stack([load_re, load_im])
        return {"operators": ops, "load": W, "has_load": bool(np.any(W != 0.0))}

    def _complex_rhs(self, crow: dict, state: dict, P, cbuf: np.ndarray) -> np.ndarray:
        flat = cbuf.view(np.float64)
        if crow["has_load"]:
            np.dot(P.T, crow["load"], out=flat.reshape(self.n, 2))
        else:
            flat.fill(0.0)
        for var, A in crow["operators"]:
            if self.sparse and _csr_matvec is not None:
                _csr_matvec(A.shape[0], A.shape[1], A.indptr, A.indices, A.data, state[var], flat)
            else:
                flat += A @ state[var]
        return cbuf

    def _nnz(self, m: str) -> int:
        X = self.mats[m]
        if X is None:
            return 0
        if self.diag[m] is not None:
            return self.n
        return X.nnz if self.sparse else X.size

    def _prepare(self, row: _Row) -> _Row:
        """Pick how the row's products are formed: per matrix, ``M @ (sum a y)`` and so on
        (passes over the vectors to combine them), or per state with the combined operator
        ``(a M + b dt C + c dt**2 K) @ y`` (no combining, a matrix per state kept); whichever
        reads fewer numbers per step."""
        n = self.n
        per_matrix = sum(self._nnz(m) + (2 * len(t) - 1) * n for m, t in row.terms.items() if t and self.mats[m] is not None)
        ops, per_state = [], 0
        for var, t in row.triples.items():
            if not any(c for c, m in zip(t, MATRICES) if self.mats[m] is not None):
                continue
            A = self.combination(t)
            if self.sparse:
                A = scipy.sparse.csr_matrix(A)
                A.sum_duplicates()
            d = _diagonal(A)
            ops.append((var, d if d is not None else A))
            per_state += n if d is not None else (A.nnz if self.sparse else A.size)
        if per_state < per_matrix:
            row.operators = ops
        return row

    def _coupled_factor(self, blocks: list):
        """The block matrix ``[[a M + b dt C + c dt**2 K]]`` with each DOF's unknowns adjacent, factored."""
        r = len(blocks)
        parts = []
        for i in range(r):
            for j in range(r):
                if any(x != 0 for x in blocks[i][j]):
                    unit = np.zeros((r, r))
                    unit[i, j] = 1.0
                    E = self.combination(blocks[i][j])
                    parts.append(scipy.sparse.kron(E, unit, format="csc") if self.sparse else np.kron(E, unit))
        A = parts[0]
        for p in parts[1:]:
            A = A + p
        label = f"coupled {r}N x {r}N step matrix of method {self.name!r} at dt = {self.dt!r}"
        return _Factor(scipy.sparse.csc_matrix(A) if self.sparse else A, label, symmetric=False)

    def _coupled_first_order(self, b: dict, out: dict) -> dict:
        """A first-order block solved coupled: its rows as given (the record's ``rows`` of
        the block are not kept, so rebuild them from the matrix form's own rows)."""
        form = self.form
        names = list(b["unknowns"])
        rows = [r for r in form["rows"] if set(r["lhs"]) <= set(names)]
        if len(rows) != 2 or form["solve"]["eliminated"]:
            raise ValueError(f"method {self.name!r}: coupled=True needs a step of two unknowns without eliminations")
        zero = ("0", "0", "0")
        matrix = [[tuple(_number(x, self.values) for x in r["lhs"].get(v, zero)) for v in names] for r in rows]
        return {"kind": "coupled", "unknowns": names, "rows": [self._prepare(_Row(r, self.values, self.dt)) for r in rows],
                "factor": self._coupled_factor(matrix)}

    # -- stability of a conditionally stable method

    def _check_stability(self) -> None:
        """Refuse a step beyond a conditionally stable method's limit (``dt omega_max``
        against the record's undamped ``stability_limit``)."""
        try:
            limit = method_facts.stability_limit(self.name, self.params)
        except ValueError:
            return  # no record for this method: the run's overflow check remains
        if limit is None or math.isinf(limit):
            return
        wmax = self.omega_max()
        if wmax is not None and self.dt * wmax > limit:
            raise ValueError(
                f"unstable step: method {self.name!r} is only conditionally stable, for Omega = dt * omega <= "
                f"{limit:.6g} (its spectral radius exceeds 1 just beyond); the highest mode of (K, M), mode {self.n} "
                f"of {self.n} with omega = {wmax:.6g} rad/s, has Omega = {self.dt * wmax:.6g} at dt = {self.dt!r}: "
                f"use dt <= {limit / wmax:.6g}, or an unconditionally stable method"
            )

    def _check_stiffness(self, K) -> None:
        """Say so (a RuntimeWarning) when K is not symmetric, or has a negative eigenvalue
        (a mode that grows as exp(sqrt(-lambda) t), physically), rather than run on silently."""
        import warnings

        if not _symmetric(K):
            warnings.warn(
                f"solve_direct: K is not symmetric (largest |K - K.T| = {_asymmetry(K):.3g}, max |K| = "
                f"{_max_abs(K):.3g}); it is used as given, but the stability check (omega_max of (K, M)) "
                "is skipped and the factorisations do not use symmetry",
                RuntimeWarning, stacklevel=4,
            )
            return
        lam = self.omega2_min()
        if lam is not None and lam < 0:
            warnings.warn(
                f"solve_direct: K has a negative eigenvalue (the lowest omega**2 of (K, M) is {lam:.6g}): that mode "
                f"grows as exp({math.sqrt(-lam):.6g} t) in the exact solution too, and every method follows it",
                RuntimeWarning, stacklevel=4,
            )

    def omega2_min(self) -> float | None:
        """The lowest eigenvalue omega**2 of ``(K, M)`` (symmetric K): exactly for up to 200 DOF,
        else its sign from the inertia of K (Sylvester: the LDL^T pivots of a symmetric ordering),
        as -1.0 when one is negative; None when undecided."""
        M, K = self.mats["M"], self.mats["K"] / (self.dt * self.dt)
        if self.n <= 200:
            Md = M.toarray() if self.sparse else M
            Kd = K.toarray() if self.sparse else K
            return float(scipy.linalg.eigh(Kd, Md, eigvals_only=True, subset_by_index=[0, 0])[0])
        d = K.diagonal()
        if np.any(d < 0):
            return -1.0
        try:
            lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(K), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                          options={"SymmetricMode": True})
        except RuntimeError:
            return None  # singular: a zero eigenvalue (a rigid-body mode), not growth
        if not np.array_equal(lu.perm_r, lu.perm_c):
            return None
        return -1.0 if np.any(lu.U.diagonal() < 0) else 0.0

    def omega_max(self) -> float | None:
        """The largest natural frequency of ``(K, M)`` (symmetric K), or None."""
        M, K = self.mats["M"], self.mats["K"] / (self.dt * self.dt)
        if not _symmetric(K):
            return None
        if not self.sparse or self.n <= 200:
            Md = M.toarray() if self.sparse else M
            Kd = K.toarray() if self.sparse else K
            lam = scipy.linalg.eigh(Kd, Md, eigvals_only=True, subset_by_index=[self.n - 1, self.n - 1])
            return math.sqrt(max(float(lam[-1]), 0.0))
        d = self.diag["M"]
        if d is not None:
            s = 1.0 / np.sqrt(d)
            A = scipy.sparse.diags(s) @ K @ scipy.sparse.diags(s)
            lam = scipy.sparse.linalg.eigsh(A, k=1, which="LA", tol=1e-8, return_eigenvectors=False)
        else:
            lam = scipy.sparse.linalg.eigsh(K, k=1, M=M, which="LA", tol=1e-8, return_eigenvectors=False)
        return math.sqrt(max(float(lam[0]), 0.0)) * (1 + 1e-6)  # the tolerance, on the safe side

    # -- one step

    def _add_product(self, m: str, x: np.ndarray, out: np.ndarray, tmp: np.ndarray) -> None:
        """``out += X @ x`` for the scaled matrix ``m`` (``x`` may be overwritten)."""
        d = self.diag[m]
        if d is not None:
            np.multiply(x, d, out=tmp)
            np.add(out, tmp, out=out)
        elif self.sparse and _csr_matvec is not None:
            A = self.mats[m]
            _csr_matvec(A.shape[0], A.shape[1], A.indptr, A.indices, A.data, x, out)
        else:
            out += self.mats[m] @ x

    def _rhs(self, row: _Row, state: dict, P, out: np.ndarray, combo: np.ndarray, tmp: np.ndarray) -> np.ndarray:
        """The right-hand side of ``row`` into ``out`` (buffers ``combo``, ``tmp`` of length n)."""
        if row.has_load:
            np.dot(row.load, P, out=out)
        else:
            out.fill(0.0)
        if row.operators is not None:
            for var, A in row.operators:
                if isinstance(A, np.ndarray) and A.ndim == 1:
                    np.multiply(state[var], A, out=tmp)
                    np.add(out, tmp, out=out)
                elif self.sparse and _csr_matvec is not None:
                    _csr_matvec(A.shape[0], A.shape[1], A.indptr, A.indices, A.data, state[var], out)
                else:
                    out += A @ state[var]
            return out
        for m in MATRICES:
            terms = row.terms[m]
            if not terms or self.mats[m] is None:
                continue
            _combination(combo, _grouped(terms), state, tmp)
            self._add_product(m, combo, out, tmp)
        return out

    def _buffers(self) -> None:
        """Preallocated work arrays: right-hand sides, combinations, and two sets of computed
        outputs (a step writes one set while the state it reads lives in the other)."""
        n = self.n
        rows = max([len(b["rows"]) for b in self.blocks] + [2 if b["kind"] == "rational" else 1 for b in self.blocks])
        self._rhs_buf = [np.empty(n) for _ in range(rows)]
        self._combo, self._tmp = np.empty(n), np.empty(n)
        self._cbuf = np.empty(n, dtype=complex)
        self._cbuf2 = np.empty(n, dtype=complex)
        self._stage_x = (np.empty(n), np.empty(n))
        self._stage_r = np.empty(n)
        names = set(self.eliminated) | {x for b in self.blocks if b["kind"] in ("first_order", "rational")
                                        for x in b["unknowns"]}
        names |= {b["unknowns"][0] for b in self.blocks if b["kind"] == "factor" and b["shift"]}
        expand = {}  # a shifted unknown as its expression, for the eliminations
        for i, b in enumerate(self.blocks):
            if b["kind"] == "factor" and b["shift"]:
                terms = [(f"_x{i}", 1.0)] + sorted(b["shift"].items())
                b["shift_groups"] = _grouped(terms)
                expand[b["unknowns"][0]] = terms
            if b["kind"] == "first_order" and b.get("complex"):
                th = b["theta"]
                b["shift_real"] = [(v, ((th * pi).imag / th.imag, pi.imag / th.imag)) for v, pi in sorted(b["shift"].items())]
        self._out = [{k: np.empty(n) for k in names} for _ in range(2)]
        self._parity = 0
        self._eliminated_groups = {}
        for k, expr in self.eliminated.items():
            acc: dict = {}
            for var, c in expr:
                for v2, c2 in expand.get(var, [(var, 1.0)]):
                    acc[v2] = acc.get(v2, 0.0) + c * c2
            terms = [(v, c) for v, c in sorted(acc.items()) if abs(c) > 1e-14 * max(abs(x) for x in acc.values())]
            self._eliminated_groups[k] = _grouped(terms)

    def step(self, state: dict, P) -> dict:
        """The new scaled state from ``state`` (scaled ``u_n``, ``v_n`` (, ``a_n``)) and the
        load samples ``P`` (``len(SAMPLES) x n``). The arrays returned are reused two steps on."""
        if not hasattr(self, "_rhs_buf"):
            self._buffers()
        out = self._out[self._parity]
        self._parity ^= 1
        z = dict(state)
        for i, b in enumerate(self.blocks):
            if b["kind"] == "rational":
                self._rational_step(b, z, P, out)
                continue
            if b.get("crow") is None:
                rhs = [self._rhs(r, z, P, buf, self._combo, self._tmp) for r, buf in zip(b["rows"], self._rhs_buf)]
            if b["kind"] == "factor":
                x = b["factor"].solve(rhs[0])
                name = b["unknowns"][0]
                if b["shift"]:
                    z[f"_x{i}"] = x
                    z[name] = _combination(out[name], b["shift_groups"], z, self._tmp)
                else:
                    z[name] = x
            elif b["kind"] == "first_order":
                x0, x1 = b["unknowns"]
                if b["complex"]:
                    th = b["theta"]
                    w = b["factor"].solve(self._complex_rhs(b["crow"], z, P, self._cbuf))
                    # x = Im(theta w)/Im(theta), x' = Im(w)/Im(theta)
                    np.multiply(w.imag, 1.0 / th.imag, out=out[x1])
                    np.multiply(w.imag, th.real / th.imag, out=out[x0])
                    np.add(out[x0], w.real, out=out[x0])
                    for var, (c0, c1) in b["shift_real"]:  # w = Delta + sum pi y
                        _axpy(out[x0], c0, z[var], self._tmp)
                        _axpy(out[x1], c1, z[var], self._tmp)
                else:
                    t1, t2 = b["theta"]
                    w1 = b["factors"][0].solve(rhs[0])
                    w2 = b["factors"][1].solve(rhs[1])
                    np.multiply(w1, t1 / (t1 - t2), out=out[x0])
                    _axpy(out[x0], -t2 / (t1 - t2), w2, self._tmp)
                    np.subtract(w1, w2, out=out[x1])
                    out[x1] *= 1.0 / (t1 - t2)
                z[x0], z[x1] = out[x0], out[x1]
            else:
                r = len(b["unknowns"])
                x = b["factor"].solve(np.column_stack(rhs).ravel()).reshape(self.n, r)
                for j, name in enumerate(b["unknowns"]):
                    z[name] = np.ascontiguousarray(x[:, j])
        for name, groups in self._eliminated_groups.items():
            z[name] = _combination(out[name], groups, z, self._tmp)
        new = self.form["unknowns"][: len(self.states)]
        return {k: z[n] for k, n in zip(self.form["knowns"], new)}

    # -- a run

    def run(self, n_steps: int, *, load=None, u0=None, v0=None, record=None, progress=None):
        """``(t, U, V)`` of ``n_steps`` steps (see :func:`solve_direct`)."""
        _, n_steps = _check_step(self.dt, n_steps)
        n, dt = self.n, self.dt
        u = _vector("u0", u0, n)
        v = _vector("v0", v0, n)
        loads = _Loads(load, n, n_steps, dt, self.samples)
        project = _recorder(record, n, n_steps)
        knowns = self.form["knowns"]
        state = {knowns[0]: u, knowns[1]: dt * v}
        if "a" in self.states:
            if self.samples[0] != 0.0:
                raise ValueError(f"method {self.name!r}: a state with the acceleration needs a sample at 0")
            p0 = loads.first() if n_steps else (loads.at_zero())
            Cv = self.mats["C"] @ v / dt if self.mats["C"] is not None else 0.0
            a0 = self.mass.solve(p0 - Cv - (self.mats["K"] @ u) / (dt * dt))
            state[knowns[self.states.index("a")]] = dt * dt * a0
        for name in knowns:
            if name not in state:  # a history state: zero until the start-up steps have written it
                state[name] = np.zeros(n)
        t = np.arange(n_steps + 1) * dt
        U = np.empty((n_steps + 1, project.width))
        V = np.empty((n_steps + 1, project.width))
        U[0], V[0] = project(u), project(v)
        report = _Progress(progress, n_steps, self.name)
        with np.errstate(over="ignore", invalid="ignore"):  # an overflow is reported below, by name
            self._loop(loads, state, U, V, project, report, n_steps)
        report.done()
        return t, U, V

    def _loop(self, loads, state, U, V, project, report, n_steps) -> None:
        dt = self.dt
        uname, vname = self.form["knowns"][0], self.form["knowns"][1]
        steppers = [sub.step for sub, steps in self.startup for _ in range(steps)]
        for i, P in enumerate(loads.steps()):
            state = (steppers[i] if i < len(steppers) else self.step)(state, P)
            if (i & 7 == 7 or i == n_steps - 1) and not math.isfinite(float(state[uname].sum()) + float(state[vname].sum())):
                raise ValueError(
                    f"solve_direct: the solution overflowed at step {i + 1} (t = {(i + 1) * dt:.6g}) with method "
                    f"{self.name!r} and dt = {dt!r}: an unstable step, or a load too large for float64"
                )
            U[i + 1] = project(state[uname])
            V[i + 1] = project(state[vname]) / dt
            report(i + 1)
