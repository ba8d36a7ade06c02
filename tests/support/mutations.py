"""Mutation testing: does the test suite catch deliberate bugs in the engine and the kernels?

``make mutate`` runs this script; ``make test`` does not (it runs the whole
suite once per mutation). Each entry of :data:`MUTATIONS` replaces one exact
snippet of one file in a temporary copy of the repository (the working tree is
never touched), brings ``generated/`` up to date in the copy for a file outside
``generated/`` (a derive without ``--force``: it re-derives exactly the methods
whose MANIFEST input key the mutation changes, every method for a file of the
derive flow, one for a registry entry, none for a run-side file), runs the test suite there
without the freshness test (``tests/repo/test_generated_fresh.py``, which flags
any derive-side change whether or not it matters), and reports the mutation as
killed, with the tests that failed (the suite stops at the first, on every core, unless other
pytest arguments are given), or survived. A baseline run of the
unmutated copy comes first; a test that fails there kills nothing.

A target is a dotted module name (``postint.symbolic.methods.quadrature``), a module and an
object in it (``postint.symbolic.methods.postintegration:derive``: the file that defines the object, so
that a module moved behind a re-exporting shim is still found), or a path
relative to the repository root. A snippet found other than exactly once in
its file stops the run with an error, never a silent pass: when code moves or
changes, update the entry.

Usage::

    python tests/support/mutations.py [--only ID,ID] [--timeout S] [--keep] [--json PATH] [-- PYTEST ARGS]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from repo_paths import ROOT

FRESHNESS = "tests/repo/test_generated_fresh.py"


@dataclass(frozen=True)
class Mutation:
    id: str
    target: str  # dotted module, "module:object", or a repo-relative path
    old: str  # exact snippet, found exactly once in the target file
    new: str
    breaks: str  # what the mutation breaks, in a sentence


_DAMPED_ACCELERATION = "return force_at(c) - 2 * xi * w * vc - w**2 * uc"

MUTATIONS: tuple[Mutation, ...] = (
    Mutation(
        "quadrature_weight", "postint.symbolic.methods.quadrature:simpson",
        "(sp.Rational(1, 6), sp.Rational(2, 3), sp.Rational(1, 6))",
        "(sp.Rational(1, 4), sp.Rational(1, 2), sp.Rational(1, 4))",
        "Simpson's weights become (1/4, 1/2, 1/4): still consistent (they sum to 1 and integrate (1 - s) "
        "exactly), so the derivation's own checks pass, but PI3 is no longer fourth order",
    ),
    Mutation(
        "damping_factor", "postint.symbolic.methods.postintegration:derive",
        _DAMPED_ACCELERATION,
        "return force_at(c) - xi * w * vc - w**2 * uc",
        "the damping term of the acceleration from eq. (4) loses its factor 2 (xi omega u' for 2 xi omega u'), "
        "every method; nothing changes undamped",
    ),
    Mutation(
        "damping_velocity", "postint.symbolic.methods.postintegration:derive",
        _DAMPED_ACCELERATION,
        "return force_at(c) - 2 * xi * w * ((1 - c) * vn + c * v1) - w**2 * uc",
        "the damping term uses the velocity interpolated linearly between v_n and v_{n+1}: for PI3 that is not "
        "the cubic Hermite's derivative (exact undamped, consistent damped, not fourth order damped); the "
        "Newmark family, whose velocity is linear anyway, is unchanged",
    ),
    Mutation(
        "end_acceleration", "postint.symbolic.methods.postintegration:derive",
        "motion = (force_at(sp.Integer(0)) - 2 * xi * w * vn - w**2 * un, force_at(sp.Integer(1)) - 2 * xi * w * v1 - w**2 * u1)",
        "motion = (force_at(sp.Integer(0)) - xi * w * vn - w**2 * un, force_at(sp.Integer(1)) - xi * w * v1 - w**2 * u1)",
        "the end accelerations a_n, a_{n+1} from eq. (4) with xi in place of 2 xi, as the quintic Hermite "
        "interpolant uses them (quintic_lobatto4)",
    ),
    Mutation(
        "kernel_small_omega", "generated/postint_kernels/pi3.py",
        "        _p2 = _dd.from_d(-12.0)\n",
        "        _p2 = _dd.from_d(-11.0)\n",
        "PI3's A[0,1] = 12 dt (12 - Omega**2)/d: the Omega**2 coefficient -12 becomes -11 in the numpy "
        "kernel's Omega <= 1 branch (Horner in Omega)",
    ),
    Mutation(
        "kernel_large_omega", "generated/postint_kernels/pi3.py",
        "    _p2 = _dd.add_d(_dd.mul(_p2, _w), -12.0)\n",
        "    _p2 = _dd.add_d(_dd.mul(_p2, _w), -11.0)\n",
        "the same coefficient in the numpy kernel's Omega > 1 branch (Horner in 1/Omega)",
    ),
    Mutation(
        "native_small_omega", "generated/postint_kernels/pi3.c",
        "        dd _p2 = dd_from_d(-12.0);\n",
        "        dd _p2 = dd_from_d(-11.0);\n",
        "the same coefficient in the C accelerator's Omega <= 1 branch",
    ),
    Mutation(
        "native_large_omega", "generated/postint_kernels/pi3.c",
        "        _p2 = dd_add_d(dd_mul(_p2, _w), -12.0);\n",
        "        _p2 = dd_add_d(dd_mul(_p2, _w), -11.0);\n",
        "the same coefficient in the C accelerator's Omega > 1 branch",
    ),
    Mutation(
        "runtime_transfer_numerator", "src/postint/codegen/runtime/_frequency.py",
        "num = (z - a11) * bk[0] + a01 * bk[1]",
        "num = (z - a00) * bk[0] + a01 * bk[1]",
        "the runtime's eq. (27) numerator of H_u with A[0,0] for A[1,1]: equal for PI3 and the trapezoidal "
        "rule undamped (A[0,0] = A[1,1]), wrong for the linear acceleration method and Newmark with "
        "gamma != 1/2",
    ),
    Mutation(
        "kernel_scale_once", "generated/postint_kernels/pi3.c",
        "        out[2] = ldexp(_e2.hi, 2 * _xOmega + -1 * _xdt);\n",
        "        out[2] = ldexp(_e2.hi, 2 * _xOmega + -1 * _xdt) * (1.0 + 0x1p-50);\n",
        "the C accelerator's final scaling of PI3's A[1,0] (Omega <= 1) off by 8 ulp: the numpy fallback and "
        "the accuracy bound of one ulp disagree with it",
    ),
    Mutation(
        "reparam_kernel_coefficient", "generated/postint_kernels/_generalized_alpha_rho_inf.c",
        "    const dd _tmp10 = dd_mul_d(_tmp1, 2.0);\n",
        "    const dd _tmp10 = dd_mul_d(_tmp1, 2.0000000001);\n",
        "a coefficient of generalized-alpha's kernels in rho_inf (the reparametrisation's own module) off by "
        "5e-11 relative: only the rho_inf route sees it",
    ),
    Mutation(
        "direct_negative_stiffness", "postint.numeric.direct:DirectSolver",
        "        if lam is not None and lam < 0:\n",
        "        if lam is not None and lam < -1e300:\n",
        "solve_direct runs a K with a negative eigenvalue into exponential growth without a word again",
    ),
    Mutation(
        "family_leading_coefficient", "postint.symbolic.analysis.family_stability:critical_values",
        "        add(fw.LC())\n",
        "",
        "a family's critical parameter values forget where a boundary candidate's root in Omega**2 escapes "
        "to infinity: HHT's alpha = -1/2 (alpha**2 (2 alpha + 1) w + 4) is lost, and the interval test point "
        "lands on it",
    ),
    Mutation(
        "quadratic_condition", "postint.symbolic.analysis.stability:_params_condition",
        "disc = _param_rel(p1**2 - 4 * p0 * p2, params",
        "disc = _param_rel(p1**2 - 2 * p0 * p2, params",
        "a quadratic p0 + p1 w + p2 w**2 >= 0 on w > 0 judged by p1**2 <= 2 p0 p2 (the discriminant's 4 "
        "halved): too strict, Bathe's and the quadratic Schur-Cohn conditions change",
    ),
)


class MutationError(RuntimeError):
    """A mutation that cannot be applied as written (target or snippet not found)."""


_IGNORE = shutil.ignore_patterns(".git", ".venv", "__pycache__", ".pytest_cache", ".hypothesis", "*.egg-info",
                                 "build", ".cache", "*.pyc", "*.so")


#: a mutation is killed by its first failing test: the suite stops there (-x), on every core (-n auto)
DEFAULT_PYTEST = ("-x", "-n", "auto")


def _env(copy: Path, cache: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(str(copy / p) for p in ("src", "generated", "."))
    env["POSTINT_KERNELS_CACHE"] = str(cache)  # compiled kernels of this run only
    env.pop("PYTEST_ADDOPTS", None)
    return env


def resolve(target: str, copy: Path, env: dict) -> Path:
    """The file a target names, inside ``copy``."""
    if "/" in target or target.endswith((".py", ".c")):
        path = copy / target
    else:
        mod, _, obj = target.partition(":")
        code = ("import importlib, inspect, sys\n"
                "m = importlib.import_module(sys.argv[1])\n"
                "o = getattr(m, sys.argv[2]) if sys.argv[2] else m\n"
                "print(inspect.getsourcefile(o))\n")
        r = subprocess.run([sys.executable, "-c", code, mod, obj], cwd=copy, env=env, capture_output=True, text=True)
        if r.returncode != 0:
            raise MutationError(f"target {target!r}: cannot import it in the copy:\n{r.stderr.strip()}")
        path = Path(r.stdout.strip())
    path = path.resolve()
    if copy.resolve() not in path.parents:
        raise MutationError(f"target {target!r} resolves to {path}, outside the copy {copy}")
    if not path.is_file():
        raise MutationError(f"target {target!r}: {path} is not a file")
    return path


def apply(m: Mutation, copy: Path, env: dict) -> Path:
    """Apply ``m`` in ``copy``; the file changed. Raises MutationError unless the snippet occurs exactly once."""
    path = resolve(m.target, copy, env)
    text = path.read_text()
    n = text.count(m.old)
    if n != 1:
        raise MutationError(f"mutation {m.id!r}: the snippet occurs {n} times in {path.relative_to(copy)} "
                            f"(needs exactly 1):\n{m.old}")
    path.write_text(text.replace(m.old, m.new))
    return path


def run_tests(copy: Path, env: dict, timeout: float, extra: list[str]) -> dict:
    """Run the suite in ``copy`` (without the freshness test); the failing test ids and the summary line."""
    xml = copy / ".mutation-junit.xml"
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", f"--ignore={FRESHNESS}",
           f"--junitxml={xml}", *extra]
    t0 = time.monotonic()
    try:
        r = subprocess.run(cmd, cwd=copy, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"failed": None, "summary": f"timed out after {timeout:g} s", "seconds": timeout}
    failed = []
    if xml.exists():
        for case in ET.parse(xml).getroot().iter("testcase"):
            if case.find("failure") is not None or case.find("error") is not None:
                cls = case.get("classname", "")
                failed.append(f"{cls.replace('.', '/')}.py::{case.get('name')}" if cls else case.get("name"))
    lines = [ln for ln in r.stdout.strip().splitlines() if ln.strip()]
    return {"failed": sorted(failed), "summary": lines[-1] if lines else r.stderr.strip()[-300:],
            "returncode": r.returncode, "seconds": round(time.monotonic() - t0, 1)}


def derive(copy: Path, env: dict, timeout: float) -> dict:
    """``make derive`` in the copy, not forced: the methods whose inputs (definition, SymPy version and the
    derive flow's sources, as the MANIFEST keys them) the mutation changed are re-derived, the rest skipped.
    The copy's ``generated/`` matches its sources before the mutation (the baseline's freshness), so what is
    re-derived is what the mutation makes stale."""
    cmd = [sys.executable, "-m", "derivations.derive", "--out", str(copy / "generated")]
    t0 = time.monotonic()
    try:
        r = subprocess.run(cmd, cwd=copy, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"returncode": None, "message": f"timed out after {timeout:g} s", "seconds": timeout}
    out = {"returncode": r.returncode, "seconds": round(time.monotonic() - t0, 1),
           "rederived": [ln.split("]", 1)[1].split(":", 1)[0].strip() for ln in r.stdout.splitlines()
                         if ln.lstrip().startswith("[") and "derived in" in ln]}
    summary = [ln for ln in r.stdout.splitlines() if ln.startswith("make derive:") and " derived, " in ln]
    out["message"] = summary[-1:] or (r.stderr.strip() or r.stdout.strip()).splitlines()[-1:]
    return out


def _generated_changed(base: Path, copy: Path) -> list[str]:
    out = []
    for p in sorted((copy / "generated").rglob("*")):
        rel = p.relative_to(copy)
        if p.is_file() and "report" not in rel.parts and "__pycache__" not in rel.parts:
            q = base / rel
            if not q.exists() or q.read_bytes() != p.read_bytes():
                out.append(str(rel))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="", help="comma-separated mutation ids (default: all)")
    ap.add_argument("--timeout", type=float, default=3600.0, help="seconds per test-suite run")
    ap.add_argument("--keep", action="store_true", help="keep the temporary copies")
    ap.add_argument("--json", default="", help="write the results here as JSON")
    ap.add_argument("pytest_args", nargs="*",
                    help="passed to pytest after '--' (e.g. a subset of tests); default: " + " ".join(DEFAULT_PYTEST))
    args = ap.parse_args(argv)
    args.pytest_args = args.pytest_args or list(DEFAULT_PYTEST)

    chosen = [m for m in MUTATIONS if not args.only or m.id in args.only.split(",")]
    unknown = set(filter(None, args.only.split(","))) - {m.id for m in MUTATIONS}
    if unknown:
        print(f"unknown mutation ids: {sorted(unknown)}; known: {[m.id for m in MUTATIONS]}", file=sys.stderr)
        return 2
    tmp = Path(tempfile.mkdtemp(prefix="postint-mutations-"))
    cache = tmp / "kernel-cache"
    base = tmp / "base"
    shutil.copytree(ROOT, base, ignore=_IGNORE)
    results = []
    try:
        # every mutation must apply before anything slow runs
        for m in chosen:
            probe = tmp / "probe"
            shutil.copytree(base, probe, ignore=_IGNORE)
            apply(m, probe, _env(probe, cache))
            shutil.rmtree(probe)
        # the copies start from a generated/ that matches their sources, so that a mutation's derive re-derives
        # only what the mutation makes stale (nothing, when the working tree is consistent)
        fresh = derive(base, _env(base, cache), args.timeout)
        if fresh["returncode"] != 0:
            print(f"baseline: make derive failed in the copy: {fresh['message']}", file=sys.stderr)
            return 1
        if fresh["rederived"]:
            print(f"baseline: generated/ was stale in the working tree; re-derived {', '.join(fresh['rederived'])}",
                  flush=True)
        print(f"baseline: running the suite in {base} ...", flush=True)
        baseline = run_tests(base, _env(base, cache), args.timeout, args.pytest_args)
        if baseline["failed"] is None:
            print(f"baseline: {baseline['summary']}", file=sys.stderr)
            return 1
        print(f"baseline: {baseline['summary']} ({baseline['seconds']} s)", flush=True)
        if baseline["failed"] and "-x" in args.pytest_args:
            print(f"baseline: {len(baseline['failed'])} test(s) fail unmutated ({', '.join(baseline['failed'][:3])}); "
                  "with -x the tests after them never run, so a mutation's failures cannot be told apart: "
                  "fix the suite first, or pass other pytest arguments after '--'", file=sys.stderr)
            return 1
        already = set(baseline["failed"])
        for m in chosen:
            copy = tmp / m.id
            shutil.copytree(base, copy, ignore=_IGNORE)
            env = _env(copy, cache)
            path = apply(m, copy, env)
            res = {"id": m.id, "file": str(path.relative_to(copy)), "breaks": m.breaks}
            if "generated" not in path.relative_to(copy).parts:
                res["derive"] = derive(copy, env, args.timeout)
                res["generated_changed"] = _generated_changed(base, copy)
            tests = run_tests(copy, env, args.timeout, args.pytest_args)
            res["summary"] = tests["summary"]
            res["seconds"] = tests["seconds"]
            if tests["failed"] is None:
                res["killed_by"], res["status"] = [], "timeout"
            else:
                res["killed_by"] = [t for t in tests["failed"] if t not in already]
                res["status"] = "killed" if res["killed_by"] else "SURVIVED"
            results.append(res)
            d = res.get("derive")
            print(f"{m.id}: {res['status']} ({len(res['killed_by'])} tests; {tests['summary']}; "
                  + (f"derive rc {d['returncode']} in {d['seconds']} s, re-derived {len(d.get('rederived', []))} "
                     f"methods, generated files changed: {len(res['generated_changed'])}; " if d else "")
                  + f"tests {res['seconds']} s)", flush=True)
            if not args.keep:
                shutil.rmtree(copy, ignore_errors=True)
    except MutationError as exc:
        print(f"mutations: {exc}", file=sys.stderr)
        return 2
    finally:
        if not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)

    print("\nmutation                     status    killed by")
    for r in results:
        shown = ", ".join(r["killed_by"][:6]) + (f" (+{len(r['killed_by']) - 6} more)" if len(r["killed_by"]) > 6 else "")
        print(f"{r['id']:<28} {r['status']:<9} {shown or '-'}")
    if args.json:
        Path(args.json).write_text(json.dumps({"baseline": baseline, "mutations": results}, indent=2) + "\n")
    survived = [r["id"] for r in results if r["status"] != "killed"]
    if survived:
        print(f"\nsurvived or timed out: {', '.join(survived)}")
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
