"""The report's paper scenes (issue 5): the figures' data carry the paper's content,
section 5's error ratios, claims.json coverage, skip-if-unchanged on real scenes,
deterministic figures."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from postint.report import runner
from postint.report.claims import REQUIRED_IDS
from postint.report.scene import GENERATED, STATUSES
from postint.report.scenes import equations, frequency, section5, stability

ROOT = Path(__file__).resolve().parent.parent
PAPER_SCENES = [*frequency.SCENES, *section5.SCENES, *stability.SCENES, *equations.SCENES]

pytestmark = pytest.mark.skipif(
    not (GENERATED / "postint_kernels" / "pi3.py").exists(), reason="kernels not generated (make derive)"
)


NO_SYMPY_RUN = """
import io, sys
from pathlib import Path
from postint.report import runner
from postint.report.scenes import equations, frequency, section5, stability
scenes = frequency.SCENES + section5.SCENES + stability.SCENES + equations.SCENES
assert "sympy" not in sys.modules, "importing the scenes imported sympy"
names = [s.name for s in scenes if not s.needs_sympy]
log = io.StringIO()
rc = runner.run(names, scenes=scenes, out_dir=Path(sys.argv[1]), log=log)
assert "sympy" not in sys.modules, "a scene without needs_sympy imported sympy"
print(log.getvalue())
sys.exit(rc)
"""


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """Run the paper's scenes once into a temporary folder; return (out_dir, exit code, log).

    The scenes without SymPy run in a fresh interpreter that checks SymPy is never
    imported (neither by the scene modules nor by running them); the SymPy scenes
    then run here and the report is assembled from all stored results."""
    import io

    out = tmp_path_factory.mktemp("report")
    r = subprocess.run([sys.executable, "-c", NO_SYMPY_RUN, str(out)], cwd=ROOT, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    log = io.StringIO()
    rc = runner.run([s.name for s in PAPER_SCENES if s.needs_sympy], scenes=PAPER_SCENES, out_dir=out, log=log)
    return out, rc, r.stdout + log.getvalue()


def stored(out, name):
    return json.loads((out / ".scenes" / f"{name}.json").read_text())


def test_all_paper_scenes_run_and_only_declared_ones_import_sympy(report):
    out, rc, log = report
    assert "FAILED" not in log, log
    assert rc == 0, log
    for sc in PAPER_SCENES:
        assert (out / ".scenes" / f"{sc.name}.json").exists(), sc.name


# ------------------------------------------------------------------ section 5


def _max_errors(method, eps, nu=1.0, spp=20, periods=20):
    """Independent of the scenes: the section-5 run from the kernel and eq. (34) as printed."""
    import importlib

    k = importlib.import_module(f"postint_kernels.{method}")
    omega = nu / eps
    dt = 2 * np.pi / omega / spp
    t, u, v = k.integrate(omega, dt, spp * periods, lambda s: np.sin(nu * s))
    ue = (-omega * np.sin(nu * t) + nu * np.sin(omega * t)) / (omega * (nu**2 - omega**2))  # eq. (34)
    ve = nu * (np.cos(omega * t) - np.cos(nu * t)) / (nu**2 - omega**2)  # its derivative
    return np.max(np.abs(ue - u)), np.max(np.abs(ve - v))


@pytest.mark.parametrize("eps", [0.9, 0.99])
def test_section5_error_ratio_is_at_least_two_orders(report, eps):
    out, _, _ = report
    tu, tv = _max_errors("trapezoidal", eps)
    pu, pv = _max_errors("pi3", eps)
    # the paper: "at least two orders of magnitude lower"
    assert tu / pu >= 100 and tv / pv >= 100
    got = stored(out, "section5")["data"]["ratio"][str(eps)]
    # the scene's ratio (through postint.numeric.exact) equals the one from the printed formula;
    # 1e-8: eq. (34) as printed loses ~1/(1 - eps) digits to cancellation at eps = 0.99
    assert got["u"] == pytest.approx(tu / pu, rel=1e-8)
    assert got["v"] == pytest.approx(tv / pv, rel=1e-8)


def test_section5_claims(report):
    out, _, _ = report
    claims = {c["id"]: c for c in json.loads((out / "claims.json").read_text())}
    for cid in ("errors_two_orders_lower", "error_accumulation_faster_near_resonance", "pi3_error_accumulation_slow",
                "velocity_errors_similar", "fig5", "fig6", "eps1_exact_resonance"):
        assert claims[cid]["status"] == "reproduced", claims[cid]["detail"]


def test_fig3_fig4_envelopes_grow_as_section5_says(report):
    out, _, _ = report
    trap, pi3 = stored(out, "fig3")["data"], stored(out, "fig4")["data"]
    for data in (trap, pi3):
        for e, env in data["envelope"].items():
            assert len(env) == 20
            assert env[-1] > 10 * env[0], e  # the error accumulates over the 20 periods
    # faster as resonance is approached (trapezoidal, Figure 3): accumulation rate increases with eps
    r = [trap["rate"][e] for e in ("0.5", "0.9", "0.99")]
    assert r[0] < r[1] < r[2]
    # PI3 two orders below at each eps of Figure 4
    for e in ("0.9", "0.99"):
        assert trap["max_error"][e] / pi3["max_error"][e] >= 100


def test_fig5_fig6_and_eps1(report):
    out, _, _ = report
    for name in ("fig5", "fig6"):
        mx = stored(out, name)["data"]["max_error"]
        assert mx["trapezoidal"] / mx["pi3"] >= 100
    e1 = stored(out, "eps1")["data"]
    # exact resonance: u = (sin t - t cos t)/2 grows like t/2; over 20 periods its peak is close to 20*pi
    assert 0.95 * 20 * np.pi <= e1["exact_peak"] <= 20 * np.pi + 0.5
    assert e1["max_error"]["trapezoidal"]["u"] / e1["max_error"]["pi3"]["u"] >= 100


# ------------------------------------------------------------------ figures 1-2


def _printed_eps():
    """eqs. (30)-(31) from the SymPy transcription of the paper (not the scene's numpy copy)."""
    import sympy as sp

    from postint.reference import paper
    from postint.symbolic.symbols import Omega

    Om = 2 * sp.pi * sp.Rational(1, 5)
    return {"pi3": float(paper.EQ30.subs(Omega, Om).evalf(30)), "trapezoidal": float(paper.EQ31.subs(Omega, Om).evalf(30))}


def test_fig1_fig2_peak_where_eqs_30_31_put_it(report):
    out, _, _ = report
    want = _printed_eps()
    for name in ("fig1", "fig2"):
        peaks = stored(out, name)["data"]["peak_eps"]
        for m, w in want.items():
            # 1e-10: the peak is a numerical maximum of the transfer ratio (golden section to float spacing)
            assert abs(peaks[m]["numerical"] - w) <= 1e-10, (name, m)
            assert abs(peaks[m]["kernel"] - w) <= 1e-14
    # the spurious peaks lie below eps = 1 and PI3's is much closer to 1 (eqs. 32-33)
    p = stored(out, "fig1")["data"]["peak_eps"]
    assert p["trapezoidal"]["numerical"] < p["pi3"]["numerical"] < 1.0
    w = stored(out, "fig2")["data"]["width"]
    assert w["pi3"]["0.1"]["width"] * 5 < w["trapezoidal"]["0.1"]["width"]
    # the ratio vanishes at eps = 1 and, below the aliasing limit Omega*eps = pi, nowhere else
    # (beyond it, at 2.5 and 3.2382, the erratum sec42-numerator-zeros)
    z = stored(out, "fig1")["data"]["ratio_zeros"]
    alias = np.pi / (0.4 * np.pi)
    for m in ("pi3", "trapezoidal"):
        eps = [e for e, _ in z[m]]
        assert any(abs(e - 1) < 1e-9 for e in eps)
        assert all(abs(e - 1) < 1e-9 or e >= alias - 1e-9 for e in eps)
    assert any(abs(e - 2.5) < 1e-9 for e, _ in z["trapezoidal"])  # x = -1: the columns of B cancel


def test_transfer_ratio_peak_is_a_pole_of_eq27():
    # independent of the scene's peak search: at the printed eps of eq. (30) the transfer ratio is huge
    import postint_kernels.pi3 as k

    w = _printed_eps()["pi3"]
    Om = 0.4 * np.pi
    near = np.asarray(k.transfer_ratio(np.array([w - 1e-9, w + 1e-9]), Om))
    far = np.asarray(k.transfer_ratio(np.array([w - 1e-3, w + 1e-3]), Om))
    assert np.all(near > 1e3 * far)


# ------------------------------------------------------------------ claims.json


def test_claims_json_covers_the_ids_with_allowed_statuses(report):
    out, _, _ = report
    claims = json.loads((out / "claims.json").read_text())
    ids = [c["id"] for c in claims]
    assert len(ids) == len(set(ids))
    missing = [i for i in REQUIRED_IDS if i not in ids]
    assert not missing
    for c in claims:
        assert set(c) <= {"id", "status", "detail", "measured"}
        assert c["status"] in STATUSES
        assert c["detail"]
    # the errata are reported as such, with their evidence
    by_id = {c["id"]: c for c in claims}
    assert by_id["eq12"]["status"] == "erratum" and "1.2166" in by_id["eq12"]["detail"]
    assert by_id["lte_definition"]["status"] == "erratum"
    assert by_id["transfer_numerator"]["status"] == "erratum"
    # the text's claims are there too
    for cid in ("pi3_unconditionally_stable", "pi3_fourth_order", "resonance_below_one",
                "resonance_shift_order_of_lte", "errors_two_orders_lower", "pi3_narrower_disturbance"):
        assert cid in ids


def test_report_md_has_claims_errata_tables_and_figures(report):
    out, _, _ = report
    md = (out / "REPORT.md").read_text()
    for needle in ("## Claims", "## Errata", "eq12-A22", "Table 1", "Table 2", "paper coefficient"):
        assert needle in md
    for n in range(1, 7):
        pngs = [p.name for p in out.glob(f"fig{n}_*.png")]
        assert len(pngs) == 1, (n, pngs)
        assert f"]({pngs[0]})" in md
        assert pngs[0].startswith(f"fig{n}")


# ------------------------------------------------------------------ caching and determinism


def test_real_scene_is_skipped_when_unchanged_and_rerun_when_a_record_changes(tmp_path):
    import io

    derived = tmp_path / "derived"
    shutil.copytree(GENERATED / "derived", derived)
    sc = [s for s in section5.SCENES if s.name == "fig5"]
    out = tmp_path / "r"
    log = io.StringIO()
    assert runner.run(None, scenes=sc, out_dir=out, derived_dir=derived, log=log) == 0
    png = out / "fig5_displacement_errors_eps09.png"
    mtime = png.stat().st_mtime_ns
    log = io.StringIO()
    assert runner.run(None, scenes=sc, out_dir=out, derived_dir=derived, log=log) == 0
    assert "fig5: unchanged, skipped" in log.getvalue()
    assert png.stat().st_mtime_ns == mtime
    # a declared method's derived record changed: re-run
    rec = derived / "pi3.json"
    rec.write_text(rec.read_text() + " ")
    log = io.StringIO()
    assert runner.run(None, scenes=sc, out_dir=out, derived_dir=derived, log=log) == 0
    assert "fig5: running" in log.getvalue()


def test_figures_are_byte_identical_across_runs_and_hash_seeds(tmp_path):
    outs = []
    for seed in ("1", "987"):
        out = tmp_path / f"r{seed}"
        env = dict(os.environ, PYTHONHASHSEED=seed)
        r = subprocess.run([sys.executable, "-m", "postint.report", "--scene", "fig1,fig3", "--out", str(out)],
                           cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stdout + r.stderr
        outs.append(out)
    files = sorted(p.name for p in outs[0].glob("*.png"))
    assert files == ["fig1_transfer_ratio.png", "fig3_trapezoidal_displacement_error.png"]
    for f in files:
        assert (outs[0] / f).read_bytes() == (outs[1] / f).read_bytes(), f
    for f in (".scenes/fig1.json", ".scenes/fig3.json"):
        # the same results; only the provenance (the date of each run) may differ
        a, b = (json.loads((o / f).read_text()) for o in outs)
        assert a.pop("provenance")["machine"] == b.pop("provenance")["machine"]
        assert a == b, f


def test_scene_that_imports_sympy_undeclared_fails(tmp_path):
    code = f"""
import sys
from pathlib import Path
from postint.report import runner
from postint.report.scene import Scene, Result
def run(ctx):
    import sympy
    return Result()
sc = Scene("sneaky", "sneaky", (), {{}}, (), run)
assert "sympy" not in sys.modules
sys.exit(runner.run(None, scenes=[sc], out_dir=Path({str(tmp_path)!r})))
"""
    (tmp_path / "sneaky_scene.py").write_text(code)
    r = subprocess.run([sys.executable, str(tmp_path / "sneaky_scene.py")], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 1
    assert "does not declare needs_sympy" in r.stdout + r.stderr
