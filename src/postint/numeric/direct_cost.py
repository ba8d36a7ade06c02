"""The cost of direct integration (:func:`postint.numeric.direct.solve_direct`): the models, the
measurements and their tables, shared by ``make bench`` (:mod:`postint.bench.direct`, which runs
them at 1e3-1e6 DOF) and the report's reduced run (the ``direct_cost`` scene).

Time per step on sparse models (a shear-building chain and a 2-D membrane mesh with dashpots
at about 1 % of the DOFs) against a plain loop of factored solves of the trapezoidal rule's
effective matrix; error against run time on a damped chain against its exact solution (the
matrix exponential of the first-order system augmented by the load's oscillator); the Pade
members' time per step against PI3's. Times are minima over interleaved repetitions, BLAS on
one thread (:func:`one_blas_thread`).
"""

from __future__ import annotations

import math
import time

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

GOAL_PLAIN = 1.3  # the trapezoidal rule's step within this factor of a plain splu solve loop
GOAL_PI3 = 2.0  # PI3's step within this factor of the trapezoidal rule's at 1e5 DOF
TARGET = 1e-6  # the accuracy at which PI3 must be faster than the trapezoidal rule

#: the bench's measurement sizes; the report scene runs a smaller set
SIZES = (1_000, 10_000, 100_000)
GA = {"rho_inf": 0.8}


# ---------------------------------------------------------------- models


def _grounded_dashpots(n: int, rng, fraction: float, c: float):
    idx = np.sort(rng.choice(n, size=max(1, int(fraction * n)), replace=False))
    return scipy.sparse.csr_matrix((np.full(idx.size, c), (idx, idx)), shape=(n, n))


def chain(n: int, seed: int = 1):
    """A shear building of ``n`` storeys: ``(M, C, K, shape)`` (CSR), storey stiffness about
    1e4 and masses about 1 (omega_max about 200 rad/s), dashpots on 1 % of the storeys."""
    rng = np.random.default_rng(seed)
    k = rng.uniform(0.8e4, 1.2e4, n)
    m = rng.uniform(0.8, 1.2, n)
    main = k + np.r_[k[1:], 0.0]
    K = scipy.sparse.diags([main, -k[1:], -k[1:]], [0, 1, -1], format="csr")
    dash = np.zeros(n)
    where = rng.choice(n, size=max(1, n // 100), replace=False)
    dash[where] = 40.0
    # a dashpot in storey i joins floors i-1 and i: the same stencil as the springs
    C = scipy.sparse.diags([dash + np.r_[dash[1:], 0.0], -dash[1:], -dash[1:]], [0, 1, -1], format="csr")
    C.eliminate_zeros()
    M = scipy.sparse.diags(m, format="csr")
    shape = np.zeros(n)
    shape[-1] = 1.0  # a force at the top floor
    return M, C, K, shape


def mesh(n: int, seed: int = 2):
    """A 2-D membrane mesh of about ``n`` nodes (a square grid, springs to the four
    neighbours, the first row held by springs to the ground): ``(M, C, K, shape)``."""
    rng = np.random.default_rng(seed)
    side = max(2, int(round(math.sqrt(n))))
    N = side * side
    idx = np.arange(N).reshape(side, side)
    rows, cols, vals = [], [], []
    diag = np.zeros(N)
    k = 1e4
    for a, b in ((idx[:, :-1], idx[:, 1:]), (idx[:-1, :], idx[1:, :])):
        a, b = a.ravel(), b.ravel()
        rows += [a, b]
        cols += [b, a]
        vals += [np.full(a.size, -k)] * 2
        np.add.at(diag, a, k)
        np.add.at(diag, b, k)
    diag[idx[0]] += k  # the grounded edge
    K = scipy.sparse.csr_matrix((np.concatenate(vals + [diag]), (np.concatenate(rows + [np.arange(N)]),
                                 np.concatenate(cols + [np.arange(N)]))), shape=(N, N))
    M = scipy.sparse.diags(rng.uniform(0.8, 1.2, N), format="csr")
    C = _grounded_dashpots(N, rng, 0.01, 40.0)
    shape = np.zeros(N)
    shape[idx[-1]] = 1.0  # a line load on the free edge
    return M, C, K, shape


MODELS = {"chain": chain, "mesh": mesh}


# ---------------------------------------------------------------- time per step


def _history(t):
    return np.sin(2.0 * np.asarray(t))


def _load(shape):
    return lambda t: np.multiply.outer(_history(t), shape)


def time_per_step(model: str, n: int, n_steps: int, methods: dict, repeat: int, dt: float = 1e-3,
                  plain: bool = True, kernel=None) -> dict:
    """Factor and step times (s) of each method (``{label: (method, params, coupled)}``) and of a
    plain ``splu(E).solve`` loop, minimum over ``repeat`` interleaved repetitions.

    ``kernel(name)`` gives a kernel module (the report scene's ``ctx.kernel``); by default the
    method is passed by name.
    """
    from postint.numeric.direct import DirectSolver

    M, C, K, shape = MODELS[model](n)
    n = M.shape[0]
    record = [0, n // 2, n - 1]
    solvers, factor, loads = {}, {}, {}
    for label, (method, params, coupled) in methods.items():
        t0 = time.perf_counter()
        solvers[label] = DirectSolver(M, K, C=C, dt=dt, method=kernel(method) if kernel else method,
                                      coupled=coupled, **params)
        factor[label] = time.perf_counter() - t0
        # the load as samples at the method's sample times, made before the timing: a step's
        # cost is the solver's, with its load term, not the evaluation of a load function
        c = solvers[label].samples
        loads[label] = np.multiply.outer(_history((np.arange(n_steps)[:, None] + c[None, :]) * dt), shape)
    # every DOF moving from the start: from rest, the response far from the load is subnormal
    # (below 1e-308) for the first steps, whose arithmetic is several times slower in every
    # solve (measured 17 ms against 13 ms per step on the 1e5 mesh); the plain loop has none
    u0 = np.random.default_rng(3).uniform(-1e-3, 1e-3, n)
    lu = None
    if plain:
        E = scipy.sparse.csc_matrix(M + (dt / 2) * C + (dt * dt / 4) * K)
        t0 = time.perf_counter()
        lu = scipy.sparse.linalg.splu(E, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                      options={"SymmetricMode": True})
        factor["plain"] = time.perf_counter() - t0
    best: dict = {}
    b = np.random.default_rng(0).standard_normal(n)
    for _ in range(repeat):
        if lu is not None:
            t0 = time.perf_counter()
            for _ in range(n_steps):
                lu.solve(b)
            best["plain"] = min(best.get("plain", math.inf), (time.perf_counter() - t0) / n_steps)
        for label, s in solvers.items():
            t0 = time.perf_counter()
            s.run(n_steps, load=loads[label], u0=u0, record=record, progress=False)
            best[label] = min(best.get(label, math.inf), (time.perf_counter() - t0) / n_steps)
    nnz = {"K": int(K.nnz), "C": int(C.nnz)}
    return {"model": model, "n_dof": int(n), "n_steps": int(n_steps), "dt": dt, "nnz": nnz,
            "factor_s": factor, "step_s": best}


def step_counts(n: int, budget: float) -> int:
    """Steps per timed run: about ``budget`` seconds of PI3 (a step costs about 1e-7 s per DOF)."""
    return int(min(2000, max(10, budget / (1e-7 * n + 5e-5))))


STEP_METHODS = {
    "trapezoidal": ("trapezoidal", {}, False),
    "pi3": ("pi3", {}, False),
    "pi3_coupled": ("pi3", {}, True),
    "generalized_alpha": ("generalized_alpha", GA, False),
}


# ---------------------------------------------------------------- error against run time


def exact_chain_response(M, C, K, shape, nu: float, times: np.ndarray) -> np.ndarray:
    """``u`` at ``times`` (rows) under ``shape * (1 - cos(nu t))`` from rest: the matrix
    exponential of the first-order system augmented by the load's oscillator
    ``(s, c)' = (nu c, -nu s)`` and a constant (``scipy.sparse.linalg.expm_multiply``)."""
    n = M.shape[0]
    Mi = scipy.sparse.diags(1.0 / M.diagonal())
    g = Mi @ shape
    A = scipy.sparse.bmat([
        [None, scipy.sparse.identity(n), None],
        [-Mi @ K, -Mi @ C, scipy.sparse.csr_matrix(np.c_[np.zeros(n), -g, g])],
        [None, None, scipy.sparse.csr_matrix([[0.0, nu, 0.0], [-nu, 0.0, 0.0], [0.0, 0.0, 0.0]])],
    ], format="csr")
    x0 = np.zeros(2 * n + 3)
    x0[-2:] = 1.0  # (s, c, 1) = (sin, cos, 1) at t = 0
    X = scipy.sparse.linalg.expm_multiply(A, x0, start=0.0, stop=float(times[-1]), num=times.size, endpoint=True)
    return X[:, :n]


def smooth_load(shape, nu: float):
    """``shape * (1 - cos(nu t))``: from rest with no jump in the load or its rate, so that
    the modes far above nu are hardly excited."""
    return lambda t: np.multiply.outer(1.0 - np.cos(nu * np.asarray(t)), shape)


def work_precision(n: int, T: float, n_out: int, steps_per_out: dict, repeat: int = 2, nu: float = 2.0,
                   kernel=None) -> dict:
    """Error (relative max over the recorded outputs) and run time of each method over dt.

    ``steps_per_out``: ``{label: (method, params, [steps between outputs, ...])}``; dt =
    ``T / (n_out * m)``. Runs record every DOF at the outputs' steps only.
    """
    from postint.numeric.direct import DirectSolver

    M, C, K, shape = chain(n)
    times = np.linspace(0.0, T, n_out + 1)
    Ue = exact_chain_response(M, C, K, shape, nu, times)
    scale = float(np.max(np.abs(Ue)))
    load = smooth_load(shape, nu)
    rows = []
    for label, (method, params, ms) in steps_per_out.items():
        for m in ms:
            dt = T / (n_out * m)
            n_steps = n_out * m
            best = math.inf
            for _ in range(repeat):
                t0 = time.perf_counter()
                s = DirectSolver(M, K, C=C, dt=dt, method=kernel(method) if kernel else method, **params)
                _, U, _ = s.run(n_steps, load=load, progress=False)
                best = min(best, time.perf_counter() - t0)
            err = float(np.max(np.abs(U[::m] - Ue))) / scale
            rows.append({"method": label, "dt": dt, "n_steps": n_steps, "error": err, "seconds": best})
    return {"n_dof": n, "T": T, "nu": nu, "n_out": n_out, "rows": rows}


def time_at_error(rows: list, method: str, target: float) -> float | None:
    """The run time at ``target`` error, log-log between the two runs that bracket it, or None."""
    pts = sorted((r["error"], r["seconds"]) for r in rows if r["method"] == method and r["error"] > 0)
    for (e1, s1), (e2, s2) in zip(pts, pts[1:]):
        if e1 <= target <= e2:
            if e1 == e2:
                return s1
            w = (math.log(target) - math.log(e1)) / (math.log(e2) - math.log(e1))
            return math.exp(math.log(s1) + w * (math.log(s2) - math.log(s1)))
    return None


WP_METHODS = {
    "pi3": ("pi3", {}, [1, 2, 4, 8, 16, 32]),
    "trapezoidal": ("trapezoidal", {}, [4, 8, 16, 32, 64, 128, 256, 512]),
    "generalized_alpha": ("generalized_alpha", GA, [4, 8, 16, 32, 64, 128, 256, 512]),
}
#: the high-order comparison at TARGET_HIGH: PI3 (order 4), Pade members (orders 3 to 10) and the
#: trapezoidal rule, each over steps between outputs that bracket 1e-8 on the chain
TARGET_HIGH = 1e-8
WP_HIGH = {
    "pi3": ("pi3", {}, [2, 4, 8, 16, 32, 64, 128]),
    "pade_mixed_22": ("pade_mixed_22", {"rho_inf": 0.5}, [4, 8, 16, 32, 64, 128, 256]),
    "pade_33": ("pade_33", {}, [1, 2, 4, 8, 16, 32]),
    "pade_44": ("pade_44", {}, [1, 2, 4, 8, 16]),
    "pade_55": ("pade_55", {}, [1, 2, 4, 8, 16]),
    "trapezoidal": ("trapezoidal", {}, [64, 128, 256, 512, 1024, 2048, 4096]),
}


def pade_methods() -> dict:
    """``{label: (method, params, False)}``: PI3 and the registry's Pade members (their per-step cost
    against PI3's, goal ``M/2`` for ``[M/M]``)."""
    import postint_kernels

    out = {"pi3": ("pi3", {}, False)}
    for name in postint_kernels.METHODS:
        if name.startswith("pade_"):
            out[name] = (name, {}, False)
    return out


def pade_m(method: str) -> int | None:
    """``M`` of a Pade member (its record's ``rational_step``), else None."""
    from postint.numeric import method_facts

    rs = method_facts.record(method).get("rational_step")
    return None if rs is None else int(rs["m"])


def pade_table(results: list) -> str:
    """Markdown: per model at 1e5 DOF, ms per step of PI3 and each Pade member, and the ratio to PI3
    against the goal ``M/2``."""
    names = [k for k in results[0]["step_s"] if k not in ("pi3", "plain")] if results else []
    lines = ["| model | DOF | PI3 (ms) | " + " | ".join(f"{k} (ms), / PI3 (goal M/2)" for k in names) + " |",
             "|" + "---|" * (3 + len(names))]
    for r in results:
        s = r["step_s"]
        cells = [f"{_ms(s[k])}, {s[k] / s['pi3']:.2f} ({pade_m(k) / 2:g})" for k in names]
        lines.append(f"| {r['model']} | {r['n_dof']} | {_ms(s['pi3'])} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def pade_goals(results: list) -> dict:
    """Each Pade member's step over PI3's per model, and whether it is within ``M/2``."""
    ratio = {f"{r['model']} {r['n_dof']} {k}": r["step_s"][k] / r["step_s"]["pi3"]
             for r in results for k in r["step_s"] if k.startswith("pade_")}
    within = {k: v <= pade_m(k.rsplit(" ", 1)[1]) / 2 for k, v in ratio.items()}
    return {"pade_over_pi3_at_1e5": ratio, "pade_within_M_over_2_pi3_at_1e5": within}


def high_order_table(wp: dict, target: float = TARGET_HIGH) -> str:
    """Run time at ``target`` per method of the high-order comparison, the cheapest first."""
    times = {m: time_at_error(wp["rows"], m, target) for m in dict.fromkeys(r["method"] for r in wp["rows"])}
    lines = [f"Run time at {target:g} relative error (log-log between the bracketing runs), cheapest first:", "",
             "| method | run time (s) | against the cheapest |", "|---|---|---|"]
    have = sorted((t, m) for m, t in times.items() if t is not None)
    for t, m in have:
        lines.append(f"| {m} | {t:.3g} | {t / have[0][0]:.2f}x |")
    for m, t in times.items():
        if t is None:
            lines.append(f"| {m} | not bracketed | n/a |")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- tables


def _ms(x) -> str:
    return "n/a" if x is None or not math.isfinite(x) else (f"{x * 1e3:.3g}" if x < 10 else f"{x:.3g} s")


def step_table(results: list) -> str:
    """Markdown: per model and size, factor time and ms per step, and the ratios of the goals."""
    head = ("| model | DOF | nnz(K) | plain splu solve (ms) | trapezoidal (ms) | PI3 (ms) | PI3, coupled 2N (ms) | "
            "GA (ms) | trapezoidal / plain | PI3 / trapezoidal | factor: trapezoidal, PI3, PI3 coupled (s) | "
            "1e4 steps with the factorisation: trapezoidal, PI3 (s) |")
    lines = [head, "|" + "---|" * 12]
    for r in results:
        s, f = r["step_s"], r["factor_s"]
        ratio = lambda a, b, s=s: f"{s[a] / s[b]:.2f}" if a in s and b in s else "n/a"  # noqa: E731
        fac = ", ".join(f"{f[k]:.3g}" if k in f else "n/a" for k in ("trapezoidal", "pi3", "pi3_coupled"))
        run = ", ".join(f"{f[k] + 1e4 * s[k]:.3g}" if k in f and k in s else "n/a" for k in ("trapezoidal", "pi3"))
        lines.append(
            f"| {r['model']} | {r['n_dof']} | {r['nnz']['K']} | {_ms(s.get('plain'))} | {_ms(s.get('trapezoidal'))} | "
            f"{_ms(s.get('pi3'))} | {_ms(s.get('pi3_coupled'))} | {_ms(s.get('generalized_alpha'))} | "
            f"{ratio('trapezoidal', 'plain')} | {ratio('pi3', 'trapezoidal')} | {fac} | {run} |"
        )
    return "\n".join(lines) + "\n"


def wp_table(wp: dict, target: float = TARGET) -> str:
    lines = ["| method | dt (s) | steps | relative max error | run time (s) |", "|---|---|---|---|---|"]
    for r in wp["rows"]:
        lines.append(f"| {r['method']} | {r['dt']:.4g} | {r['n_steps']} | {r['error']:.3g} | {r['seconds']:.3g} |")
    lines.append("")
    lines.append(f"Run time at {target:g} relative error (log-log between the bracketing runs):")
    lines.append("")
    lines.append("| method | run time (s) | against PI3 |")
    lines.append("|---|---|---|")
    base = time_at_error(wp["rows"], "pi3", target)
    for m in dict.fromkeys(r["method"] for r in wp["rows"]):
        t = time_at_error(wp["rows"], m, target)
        rel = "n/a" if t is None or base is None else f"{t / base:.2f}x"
        lines.append(f"| {m} | {'not bracketed' if t is None else f'{t:.3g}'} | {rel} |")
    return "\n".join(lines) + "\n"


def goals(results: list, wp: dict) -> dict:
    """The three goals, measured: the ratios per model and size, and whether each is met
    (the 1e5 rows are the meshes' nearest square, 99856 DOF, as well)."""
    out = {}
    key = lambda r: f"{r['model']} {r['n_dof']}"  # noqa: E731
    plain = {key(r): r["step_s"]["trapezoidal"] / r["step_s"]["plain"] for r in results
             if "plain" in r["step_s"] and "trapezoidal" in r["step_s"]}
    if plain:
        out["trapezoidal_over_plain"] = plain
        out[f"trapezoidal_within_{GOAL_PLAIN:g}x_plain_at"] = sorted(k for k, v in plain.items() if v <= GOAL_PLAIN)
    big = {key(r): r["step_s"]["pi3"] / r["step_s"]["trapezoidal"] for r in results
           if r["n_dof"] >= 0.9 * SIZES[-1] and "pi3" in r["step_s"] and "trapezoidal" in r["step_s"]}
    if big:
        out["pi3_over_trapezoidal_at_1e5"] = big
        out[f"pi3_within_{GOAL_PI3:g}x_trapezoidal_at_1e5"] = max(big.values()) <= GOAL_PI3
    tp, tt = time_at_error(wp["rows"], "pi3", TARGET), time_at_error(wp["rows"], "trapezoidal", TARGET)
    if tp is not None and tt is not None:
        out["trapezoidal_over_pi3_time_at_1e-6"] = tt / tp
        out["pi3_faster_at_1e-6"] = tp < tt
    return out


def one_blas_thread():
    """BLAS on one thread while timing: on a shared machine OpenBLAS's threads wait for busy
    cores (SuperLU's complex factorisation, whose supernode products go to BLAS, measured 3.5 s
    and 38 s for the same matrix); every method is then timed on one core."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")
