"""Cost of direct integration (``postint.mdof.solve_direct``): PI3 against the trapezoidal rule.

Two measurements, side by side in one run:

1. Time per step on sparse models of 1e3, 1e4 and 1e5 DOF: a shear-building
   chain (tridiagonal K) and a 2-D membrane mesh (a square grid of springs to
   the four neighbours, one DOF per node, one edge held by springs to the
   ground), lumped masses, dashpots at about 1 % of the DOFs (non-proportional
   damping). Per model: the time to factor (``DirectSolver``: every matrix the
   plan needs), the time per step of a run (loads from a callable, a few DOFs
   recorded), and a plain loop of ``scipy.sparse.linalg.splu(E).solve`` on the
   trapezoidal rule's effective matrix ``E = M + dt C/2 + dt**2 K/4`` (the least
   a step of an implicit method can cost). The runs take the load as samples made
   before the timing (the step's load term is timed, not the evaluation of a load
   function; a run's checks of its inputs are included), from a random initial
   displacement of every DOF (from rest the far field is subnormal for the first
   steps, which slows every solve alike). PI3 by its complex first-order factor,
   and by the coupled 2N system for comparison. Times are the minimum over
   interleaved repetitions, BLAS on one thread. Goals: the trapezoidal rule within 1.3x of the plain
   loop; PI3 per step within 2x of the trapezoidal rule at 1e5 DOF.
2. Error against run time on a damped chain with dashpots on some storeys only,
   under a harmonic load from rest: PI3, the trapezoidal rule and generalized-alpha
   (rho_inf = 0.8), each over a range of dt, against the exact solution (the
   matrix exponential of the first-order system augmented by the load's
   oscillator, ``scipy.sparse.linalg.expm_multiply``). The run time at 1e-6
   relative error is interpolated (log-log) between the bracketing runs. Goal:
   PI3 faster than the trapezoidal rule there.

3. The Pade members against PI3 at 1e5 DOF (chain and mesh): time per step of each, its ratio
   to PI3's against the goal ``M/2`` for ``[M/M]`` (``solve_direct`` takes ``M/2`` complex solves
   a step, one real more for odd ``M``); and error against run time on the same damped chain at
   1e-8 relative error: PI3, the Pade members and the trapezoidal rule, the cheapest first.

At scale: the 2-D mesh of 1e6 DOF (a 1000 x 1000 grid), each method in a process of its own:
the time to factor, ms per step and the process's peak memory, for the trapezoidal rule, PI3
and the Pade members of the registry; and the trapezoidal rule's effective matrix (real
symmetric positive definite) factored by SuperLU (``splu``, as ``solve_direct`` does) and by
CHOLMOD (scikit-sparse, where installed; otherwise the reason is printed).

Also one long run, 1e5 DOF x 1e4 steps (the chain, PI3, three DOFs recorded, the
load from a callable), first, with the process's peak memory after it. Writes ``generated/report/bench/direct.json`` and
``direct.md`` (or ``--out``) and prints the tables.
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from postint.numeric.direct_cost import (  # the measurements; this module runs them at every size
    MODELS,
    SIZES,
    STEP_METHODS,
    TARGET_HIGH,
    WP_HIGH,
    WP_METHODS,
    _history,
    _load,
    chain,
    goals,
    high_order_table,
    mesh,
    one_blas_thread,
    pade_goals,
    pade_methods,
    pade_table,
    step_counts,
    step_table,
    time_per_step,
    work_precision,
    wp_table,
)
from postint.paths import REPORT

DESCRIPTION = "solve_direct: time per step of PI3 and the trapezoidal rule at 1e3-1e5 DOF, error against run time"

OUT = REPORT / "bench"


# ---------------------------------------------------------------- at scale (1e6 DOF)

SCALE_DOF = 1_000_000
SCALE_STEPS = 5


def scale_methods() -> dict:
    """``{label: (method, params)}`` at scale: the trapezoidal rule, PI3 and the registry's Pade members."""
    import postint_kernels

    out = {"trapezoidal": ("trapezoidal", {}), "pi3": ("pi3", {})}
    for name in postint_kernels.METHODS:
        if name.startswith("pade_"):
            out[name] = (name, {})
    return out


def _in_child(fn, *args):
    """``fn(*args)`` in a forked process of its own, with that process's peak RSS (MB): one method's memory."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    q = ctx.Queue()

    def target():
        try:
            res = fn(*args)
            res["peak_rss_mb"] = _peak_rss_mb()
            q.put(res)
        except Exception as exc:  # reported in the table, the other methods go on
            q.put({"error": f"{type(exc).__name__}: {exc}"})

    p = ctx.Process(target=target)
    p.start()
    res = q.get()
    p.join()
    return res


def _scale_method(n: int, method: str, params: dict, n_steps: int, dt: float) -> dict:
    from postint.numeric.direct import DirectSolver

    M, C, K, shape = mesh(n)
    t0, c0 = time.perf_counter(), time.process_time()
    s = DirectSolver(M, K, C=C, dt=dt, method=method, **params)
    factor, factor_cpu = time.perf_counter() - t0, time.process_time() - c0
    loads = np.multiply.outer(_history((np.arange(n_steps)[:, None] + s.samples[None, :]) * dt), shape)
    u0 = np.random.default_rng(3).uniform(-1e-3, 1e-3, M.shape[0])
    s.run(1, load=loads[:1], u0=u0, record=[0], progress=False)  # warm-up: buffers
    t0, c0 = time.perf_counter(), time.process_time()
    s.run(n_steps, load=loads, u0=u0, record=[0, M.shape[0] - 1], progress=False)
    step, step_cpu = (time.perf_counter() - t0) / n_steps, (time.process_time() - c0) / n_steps
    return {"n_dof": int(M.shape[0]), "factor_s": factor, "step_s": step, "factor_cpu_s": factor_cpu,
            "step_cpu_s": step_cpu, "n_steps": n_steps}


def sparse_cholesky():
    """``(cholesky, None)`` from scikit-sparse's CHOLMOD, or ``(None, reason)`` where it is not importable."""
    try:
        from sksparse.cholmod import cholesky
    except ImportError as exc:
        return None, (f"scikit-sparse is not installed ({exc}); it builds against Debian's libsuitesparse-dev "
                      "(apt-get install libsuitesparse-dev, then pip install scikit-sparse)")
    return cholesky, None


def _factor_compare(n: int, solver: str, dt: float, n_solves: int = 5) -> dict:
    M, C, K, _ = mesh(n)
    E = scipy.sparse.csc_matrix(M + (dt / 2) * C + (dt * dt / 4) * K)
    b = np.random.default_rng(0).standard_normal(E.shape[0])
    t0, c0 = time.perf_counter(), time.process_time()
    if solver == "splu":
        f = scipy.sparse.linalg.splu(E, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                     options={"SymmetricMode": True})
        nnz = int(f.L.nnz + f.U.nnz)
    else:
        cholesky, why = sparse_cholesky()
        if cholesky is None:
            raise RuntimeError(why)
        f = cholesky(E)
        nnz = int(f.L().nnz)
    factor, factor_cpu = time.perf_counter() - t0, time.process_time() - c0
    x = f.solve(b) if solver == "splu" else f(b)
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(n_solves):
        x = f.solve(b) if solver == "splu" else f(b)
    solve, solve_cpu = (time.perf_counter() - t0) / n_solves, (time.process_time() - c0) / n_solves
    resid = float(np.linalg.norm(E @ x - b) / np.linalg.norm(b))
    return {"n_dof": int(E.shape[0]), "factor_s": factor, "solve_s": solve, "factor_cpu_s": factor_cpu,
            "solve_cpu_s": solve_cpu, "factor_nnz": nnz, "residual": resid}


def at_scale(n: int = SCALE_DOF, n_steps: int = SCALE_STEPS, dt: float = 1e-3) -> dict:
    """The 1e6-DOF measurements (each in its own process): methods and the two factorisations."""
    methods = {}
    for label, (method, params) in scale_methods().items():
        print(f"  at scale: {label}, mesh of {n} DOF ...", file=sys.stderr, flush=True)
        methods[label] = _in_child(_scale_method, n, method, params, n_steps, dt)
    solvers = {}
    for solver in ("splu", "cholmod"):
        print(f"  at scale: {solver} of the trapezoidal rule's effective matrix ...", file=sys.stderr, flush=True)
        solvers[solver] = _in_child(_factor_compare, n, solver, dt)
    return {"n_dof_asked": n, "dt": dt, "methods": methods, "factorisations": solvers}


def scale_table(sc: dict) -> str:
    lines = ["Wall time, and in brackets this process's CPU time (the cost on a loaded machine):", "",
             "| method | DOF | factor (s) | ms per step | peak memory (MB) |", "|---|---|---|---|---|"]
    for label, r in sc["methods"].items():
        if "error" in r:
            lines.append(f"| {label} | | failed: {r['error']} | | |")
            continue
        lines.append(f"| {label} | {r['n_dof']} | {r['factor_s']:.3g} ({r['factor_cpu_s']:.3g}) | "
                     f"{r['step_s'] * 1e3:.4g} ({r['step_cpu_s'] * 1e3:.4g}) | {r['peak_rss_mb']:.0f} |")
    lines += ["", "The trapezoidal rule's effective matrix M + dt C/2 + dt**2 K/4 (real SPD):", "",
              "| factorisation | factor (s) | solve (ms) | nnz of the factor | relative residual | peak memory (MB) |",
              "|---|---|---|---|---|---|"]
    for solver, r in sc["factorisations"].items():
        if "error" in r:
            lines.append(f"| {solver} | not run: {r['error']} | | | | |")
            continue
        lines.append(f"| {solver} | {r['factor_s']:.3g} ({r['factor_cpu_s']:.3g}) | {r['solve_s'] * 1e3:.4g} "
                     f"({r['solve_cpu_s'] * 1e3:.4g}) | {r['factor_nnz']} | "
                     f"{r['residual']:.1e} | {r['peak_rss_mb']:.0f} |")
    return "\n".join(lines) + "\n"


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def long_run(n: int = 100_000, n_steps: int = 10_000, dt: float = 1e-3) -> dict:
    """One long run (the chain, PI3, three DOFs recorded): total time, peak memory."""
    from postint.numeric.direct import DirectSolver

    M, C, K, shape = chain(n)
    t0 = time.perf_counter()
    s = DirectSolver(M, K, C=C, dt=dt, method="pi3")
    _, U, _ = s.run(n_steps, load=_load(shape), record=[0, n // 2, n - 1], progress=None)
    return {"n_dof": n, "n_steps": n_steps, "seconds": time.perf_counter() - t0, "peak_rss_mb": _peak_rss_mb(),
            "recorded_shape": list(U.shape)}


def _pade_part(n: int, repeat: int) -> tuple:
    """Part 3: the Pade members' time per step against PI3's at ``n`` DOF (chain and mesh), and error
    against run time at :data:`TARGET_HIGH` on the damped chain; prints both tables."""
    pade = []
    for model in MODELS:
        print(f"  Pade members: {model} {n} DOF", file=sys.stderr, flush=True)
        pade.append(time_per_step(model, n, step_counts(n, 0.3), pade_methods(), repeat, plain=False))
    print("Pade members: time per step against PI3's")
    print(pade_table(pade))
    print(f"  error against run time at {TARGET_HIGH:g}: chain of 1000 DOF ...", file=sys.stderr, flush=True)
    wph = work_precision(1000, 10.0, 20, WP_HIGH, repeat=2)
    print(wp_table(wph, TARGET_HIGH))
    print(high_order_table(wph))
    return pade, wph


def main(argv=None) -> int:
    with one_blas_thread():
        return _main(argv)


def _main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m postint.bench direct", description=DESCRIPTION)
    p.add_argument("--out", type=Path, default=OUT, help=f"output folder (default {OUT})")
    p.add_argument("--repeat", type=int, default=5, help="interleaved repetitions (best of)")
    p.add_argument("--quick", action="store_true", help="sizes 1e3 and 1e4 only, no long run, no 1e6 mesh")
    p.add_argument("--scale-only", action="store_true", help="only the 1e6-DOF mesh")
    p.add_argument("--pade-only", action="store_true",
                   help="only part 3: the Pade members against PI3 at 1e5 DOF and at 1e-8 relative error")
    p.add_argument("--scale-dof", type=int, default=SCALE_DOF, help=f"DOF of the mesh at scale (default {SCALE_DOF})")
    args, _ = p.parse_known_args(argv)  # the dispatcher passes the same extra arguments to every benchmark
    from postint.bench import machine

    print(machine.line(), flush=True)
    if args.pade_only:
        pade, wph = _pade_part(SIZES[-1], args.repeat)
        args.out.mkdir(parents=True, exist_ok=True)
        data = {"machine": machine.describe(), "pade_steps": pade, "goals": pade_goals(pade),
                "work_precision_high": wph}
        (args.out / "direct_pade.json").write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
        md = ["# Direct integration: the Pade members", "", machine.line(), "",
              "## Pade members against PI3 (ms per step)", "", pade_table(pade),
              f"## Error against run time at {TARGET_HIGH:g}", "", wp_table(wph, TARGET_HIGH), high_order_table(wph)]
        (args.out / "direct_pade.md").write_text("\n".join(md))
        print(f"wrote {args.out / 'direct_pade.json'} and {args.out / 'direct_pade.md'}")
        return 0
    if args.scale_only:
        sc = at_scale(args.scale_dof)
        print(f"at scale: 2-D mesh, {args.scale_dof} DOF asked, {SCALE_STEPS} timed steps per method")
        print(scale_table(sc))
        return 0
    sizes = SIZES[:2] if args.quick else SIZES
    longrun = None
    if not args.quick:  # first, so that the peak memory is this run's
        print("  long run: 1e5 DOF x 1e4 steps (PI3) ...", file=sys.stderr, flush=True)
        longrun = long_run()
    results = []
    for model in MODELS:
        for n in sizes:
            steps = step_counts(n, 0.3)
            print(f"  {model} {n} DOF: {steps} steps per timed run, best of {args.repeat}", file=sys.stderr, flush=True)
            results.append(time_per_step(model, n, steps, STEP_METHODS, args.repeat))
    print("time per step (ms), minimum over interleaved repetitions; factorisation in the last column")
    print(step_table(results))
    pade, wph = _pade_part(sizes[-1], args.repeat)
    print("  error against run time: chain of 1000 DOF ...", file=sys.stderr, flush=True)
    wp = work_precision(1000, 10.0, 20, WP_METHODS, repeat=2)
    print(f"error against run time: chain of {wp['n_dof']} DOF, dashpots on 1 % of the storeys, "
          f"load 1 - cos({wp['nu']} t) at the top from rest, t in [0, {wp['T']}], error at {wp['n_out']} outputs")
    print(wp_table(wp))
    if longrun:
        print(f"long run: PI3, chain of {longrun['n_dof']} DOF x {longrun['n_steps']} steps, record 3 DOFs: "
              f"{longrun['seconds']:.1f} s, peak RSS {longrun['peak_rss_mb']:.0f} MB")
    sc = None
    if not args.quick:
        sc = at_scale(args.scale_dof)
        print(f"at scale: 2-D mesh, {args.scale_dof} DOF asked, {SCALE_STEPS} timed steps per method")
        print(scale_table(sc))
    g = {**goals(results, wp), **pade_goals(pade)}
    print("goals:", json.dumps(g, indent=1))
    args.out.mkdir(parents=True, exist_ok=True)
    data = {"machine": machine.describe(), "steps": results, "work_precision": wp, "long_run": longrun,
            "at_scale": sc, "goals": g, "pade_steps": pade, "work_precision_high": wph}
    (args.out / "direct.json").write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    md = ["# Direct integration: cost per step and error against run time", "", machine.line(), "",
          "## Time per step (ms)", "", step_table(results), "## Pade members against PI3 (ms per step)", "",
          pade_table(pade), "## Error against run time", "", wp_table(wp),
          f"## Error against run time at {TARGET_HIGH:g}", "", wp_table(wph, TARGET_HIGH), high_order_table(wph)]
    if longrun:
        md += ["## Long run", "", f"PI3, chain of {longrun['n_dof']} DOF x {longrun['n_steps']} steps, 3 DOFs recorded: "
               f"{longrun['seconds']:.1f} s, peak RSS {longrun['peak_rss_mb']:.0f} MB", ""]
    if sc:
        md += ["## At scale (1e6 DOF)", "", scale_table(sc)]
    md += ["## Goals", "", "```", json.dumps(g, indent=1), "```", ""]
    (args.out / "direct.md").write_text("\n".join(md))
    print(f"wrote {args.out / 'direct.json'} and {args.out / 'direct.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
