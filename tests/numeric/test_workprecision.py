"""Work-precision machinery: orders from a small sweep, floors, fits, norms, tables. No test asserts a time."""

from __future__ import annotations

import math

import numpy as np
import pytest

from postint.numeric import workprecision as wp
from postint.numeric.workprecision import measures, methods, study, sweep
from postint.numeric.workprecision.problems import from_spec

#: a sweep that does not time (one run per point) and does not stop early
UNTIMED = dict(rtols=(), budget=0.0, min_repeats=0, max_repeats=0, stop_after_floor=0)


def _orders(problem, names, steps_per_period):
    spec = wp.SweepSpec(steps_per_period=tuple(steps_per_period), **UNTIMED)
    pts = wp.run_sweep(problem, [wp.METHODS[n] for n in names], spec)
    return {f.method: f for f in wp.fits(pts)}, pts


# Expected orders in displacement: PI3 fourth (Table 1); trapezoidal and linear acceleration second;
# Newmark gamma = 0.6 first (gamma != 1/2). Fox-Goodwin second: its displacements obey Numerov's
# fourth-order three-term recurrence, but its one-step start u1 = u0 + dt v0 + dt^2 ((1/2 - beta) a0
# + beta a1) misses dt^3 u'''(0) (1/6 - beta) = dt^3 u'''(0)/12, which the recurrence carries as a
# free oscillation of amplitude O(dt^3/Omega) = O(dt^2); here u'''(0) = f'(0) = nu != 0 (see
# test_fox_goodwin_order_depends_on_the_start). Tolerance 0.1: the fit spans a finite dt range
# where the next error term still tilts the slope by a few hundredths (measured: < 0.011).
EXPECTED = {"pi3": (4.0, 0.1), "trapezoidal": (2.0, 0.1), "linear_acceleration": (2.0, 0.1),
            "fox_goodwin": (2.0, 0.1), "newmark_dissipative": (1.0, 0.1)}


@pytest.mark.parametrize("problem", [wp.section5(0.9, periods=2.0), wp.section5(1.0, periods=2.0),
                                     wp.section5(0.9, xi=0.05, periods=2.0)], ids=lambda p: p.name)
def test_observed_orders_section5(problem):
    fits, pts = _orders(problem, list(EXPECTED), [10 * 2**k for k in range(10)])
    for name, (p, tol) in EXPECTED.items():
        f = fits[name].fit
        assert f.n_points >= 3, (name, f)
        assert abs(f.order - p) < tol, (name, f.order)


def test_fox_goodwin_order_depends_on_the_start():
    """Fox-Goodwin from rest: second order under sin(nu t) (u'''(0) = nu), fourth under cos(nu t)
    (u'''(0) = f'(0) = 0, and the start's dt^4 term vanishes too: 1/24 - beta/2 = 0)."""
    import postint_kernels.newmark as newmark
    from postint.numeric import exact

    omega, nu = 1 / 0.9, 1.0
    t_f = 2 * (2 * math.pi / omega)
    orders = {}
    for name, f, ref in (("sin", np.sin, exact.sine_response), ("cos", np.cos, exact.cosine_response)):
        dts, errs = [], []
        for n in (40, 80, 160, 320, 640, 1280):
            t, u, _ = newmark.integrate(omega, t_f / n, n, lambda t, f=f: f(nu * t), beta=1 / 12, gamma=0.5)
            dts.append(t_f / n)
            errs.append(wp.error_norms(u, ref(omega, nu, t)[0])["max"])
        orders[name] = wp.observed_order(dts, errs).order
    assert abs(orders["sin"] - 2.0) < 0.1 and abs(orders["cos"] - 4.0) < 0.1, orders


def test_observed_orders_building():
    """The modal path (postint.numeric.mdof with the kernels) on a small building keeps the orders."""
    problem = wp.shear_building(5, periods=2.0)
    names = ["pi3", "trapezoidal"]
    fits, pts = _orders(problem, names, [20 * 2**k for k in range(8)])
    for name in names:
        p, tol = EXPECTED[name]
        assert abs(fits[name].fit.order - p) < tol, (name, fits[name].fit)


def test_unstable_runs_are_not_fitted():
    """Linear acceleration is stable only for Omega < 2 sqrt(3) (the building's top mode at coarse dt):
    the diverged runs carry no accuracy and stay out of the fit and the floor."""
    problem = wp.shear_building(20, periods=1.0)
    fits, pts = _orders(problem, ["linear_acceleration"], [10, 20, 160, 320, 640, 1280])
    coarse = [p for p in pts if p.n_steps <= 20]
    assert all(not (p.err_max < 1) for p in coarse)  # Omega_max = 26 * 2 pi / m > 2 sqrt(3) for m <= 20
    f = fits["linear_acceleration"]
    assert abs(f.fit.order - 2.0) < 0.1 and f.fit.dt_max < problem.t_f / 20


def test_floor_synthetic():
    # e = a n^-4 + b n: truncation falls, round-off grows; the minimum is at n* = (4a/b)^(1/5)
    a, b = 1.0, 1e-18
    n = np.array([2**k for k in range(4, 24)], dtype=float)
    e = a * n**-4 + b * n
    fl = wp.roundoff_floor(n, e)
    assert fl.reached
    i_min = int(np.argmin(e))
    assert fl.n_steps <= n[i_min] and fl.error <= 2 * e[i_min]
    n_star = (4 * a / b) ** 0.2
    assert n_star / 4 <= fl.n_steps <= n_star  # the doubling grid and the 2x allowance put it within 2 octaves
    # a pure power law never reaches its floor
    fl2 = wp.roundoff_floor(n, a * n**-4)
    assert not fl2.reached and fl2.n_steps == n[-1]
    # diverged (inf, NaN) and useless (>= 1) runs are ignored
    e3 = np.concatenate([[np.inf, np.nan, 5.0], a * n[3:] ** -4 + b * n[3:]])
    assert wp.roundoff_floor(n, e3) == fl


def test_observed_order_synthetic():
    h = 2.0 ** -np.arange(1, 25)
    # second order with a pre-asymptotic third-order term, a round-off floor and an O(1) saturation
    e = np.minimum(h**2 * (1 + 3 * h), 0.5) + 1e-15 / h
    f = wp.observed_order(h, e)
    # the local slope is 2 + 3h/(1 + 3h) before round-off: the window keeps slopes within 0.1 of the fit,
    # so the coarse points with slopes above 2.2 (h > 0.1) are out and the bias is below 0.1
    assert abs(f.order - 2.0) < 0.1 and f.dt_max < 0.1
    assert f.n_points >= 5
    fl = wp.roundoff_floor(1 / h, e)
    assert f.dt_min > 1 / fl.n_steps  # the fit stops before the floor
    # too few admissible points: NaN, not a guess
    g = wp.observed_order(h[:2], h[:2] ** 2)
    assert math.isnan(g.order)


def test_error_norms():
    t = np.linspace(0, 1, 11)
    ue = np.cos(2 * np.pi * t) + 2.0  # max |ue| = 3 at t = 0 and 1
    u = ue.copy()
    u[3] += 0.3
    u[-1] -= 0.1
    n = wp.error_norms(u, ue)
    assert n["max"] == pytest.approx(0.3 / 3.0, rel=1e-12)
    assert n["final"] == pytest.approx(0.1 / 3.0, rel=1e-12)
    assert n["rms"] == pytest.approx(math.sqrt((0.09 + 0.01) / 11) / math.sqrt(np.mean(ue**2)), rel=1e-12)
    bad = u.copy()
    bad[2] = np.nan
    assert wp.error_norms(bad, ue)["max"] == math.inf
    with pytest.raises(ValueError):
        wp.error_norms(u[:-1], ue)


def test_time_call_counts():
    calls = []
    t = wp.time_call(lambda: calls.append(1), budget=0.0, min_repeats=2, max_repeats=3, batch_time=0.0, first=1.0)
    assert t.repeats == 2 and t.number == 1 and len(calls) == 2 and t.seconds >= 0


def test_time_call_keeps_least_and_slowest_repeat(monkeypatch):
    """A scripted clock: batches of 3, 5 and 2 units; the least is 2, the slowest 5."""

    ticks = iter([0.0, 3.0, 10.0, 15.0, 20.0, 22.0])
    monkeypatch.setattr(measures.time, "perf_counter", lambda: next(ticks))
    t = wp.time_call(lambda: None, budget=0.0, min_repeats=3, max_repeats=3, batch_time=0.0, first=1.0)
    assert (t.repeats, t.number, t.seconds, t.seconds_max) == (3, 1, 2.0, 5.0)
    # no repeat: the first run is both
    t0 = wp.time_call(lambda: None, budget=0.0, min_repeats=0, max_repeats=0, first=0.5)
    assert (t0.repeats, t0.seconds, t0.seconds_max) == (0, 0.5, 0.5)


def test_solve_ivp_runs_converge():
    problem = wp.section5(0.9, periods=2.0)
    errs = {}
    for name in ("DOP853", "RK45", "Radau"):
        for rtol in (1e-4, 1e-8):
            run = methods.prepare(problem, wp.METHODS[name], rtol)
            t, u = run.work()
            assert t.shape == problem.check_grid().shape and u.shape == t.shape
            errs[name, rtol] = wp.error_norms(u, problem.exact(t))["max"]
            assert run.counters["nfev"] > 0
        # four decades of rtol buy at least two decades of error (adaptive control is not exact)
        assert errs[name, 1e-8] < errs[name, 1e-4] / 100, (name, errs)


def test_building_exact_against_tight_solve():
    """The building's exact solution (modal sum of postint.numeric.exact.sine_response) against DOP853 at rtol 1e-12
    on the physical first-order system, independent of the modal decomposition."""
    from scipy.integrate import solve_ivp

    problem = wp.shear_building(6, periods=2.0)
    J, g = methods.first_order(problem)
    t = problem.check_grid()
    sol = solve_ivp(lambda s, y: J @ y + g * math.sin(problem.nu * s), (0, problem.t_f), np.zeros(12),
                    method="DOP853", rtol=1e-12, atol=1e-14, t_eval=t)
    u = sol.y[:6].T
    # rtol 1e-12 over ~2 periods: the solver's own error is far below 1e-8
    assert wp.error_norms(u, problem.exact(t))["max"] < 1e-8


def test_goal_comparison_settings_are_minimal():
    problem = wp.section5(0.9, periods=2.0)
    target = 1e-6
    g = wp.goal_comparison(problem, target, rounds=1, budget=0.0)
    assert g["pi3"]["err_max"] <= target and g["DOP853"]["err_max"] <= target
    n = g["pi3"]["n_steps"]
    t, u = methods.prepare(problem, wp.METHODS["pi3"], n - 1).work()
    assert wp.error_norms(u, problem.exact(t))["max"] > target  # one step fewer misses the target
    assert g["ratio"] > 0 and math.isfinite(g["ratio"])


def _pt(problem, method, setting, seconds, err):
    kernel = wp.METHODS[method].kind == methods.KERNEL
    return sweep.Point(problem, method, float(setting), 1.0 / setting if kernel else math.nan,
                       int(setting) if kernel else 0, seconds, 1, 1, err, err, err, 1, 0, 0)


def test_target_table_picks_the_cheapest_run_that_reaches_the_target():
    pts = [
        _pt("p", "pi3", 100, 1e-4, 1e-3), _pt("p", "pi3", 200, 2e-4, 1e-5), _pt("p", "pi3", 400, 4e-4, 5e-7),
        _pt("p", "trapezoidal", 100, 5e-5, 2e-3), _pt("p", "trapezoidal", 1000, 3e-4, 8e-4),
        _pt("p", "DOP853", 1e-3, 1e-2, 1e-3), _pt("p", "DOP853", 1e-6, 3e-2, 9e-7),
    ]
    rows = {r["target"]: r for r in wp.target_table(pts, targets=(1e-3, 1e-6, 1e-9))}
    assert rows[1e-3]["method"] == "pi3" and rows[1e-3]["seconds"] == 1e-4  # trapezoidal's 5e-5 run misses
    assert rows[1e-3]["speedup"] == pytest.approx(1e-2 / 1e-4)
    assert rows[1e-6]["method"] == "pi3" and rows[1e-6]["setting"] == 400
    assert rows[1e-6]["speedup"] == pytest.approx(3e-2 / 4e-4)
    assert rows[1e-9]["method"] == "" and math.isnan(rows[1e-9]["speedup"])
    assert math.isnan(rows[1e-6]["per_method"]["trapezoidal"])


def test_study_end_to_end_small():
    """A tiny study through run_study, the tables, the CSV and both figures (names contain 'work')."""
    s = study.Study(
        problems=(wp.section5(0.9, periods=2.0).spec, wp.shear_building(4, periods=1.0).spec),
        methods=("trapezoidal", "pi3", "DOP853"),
        sweep=wp.SweepSpec(steps_per_period=(20, 40, 80, 160), rtols=(1e-4, 1e-6), budget=0.0, min_repeats=0,
                           max_repeats=0),
        targets=(1e-3, 1e-6),
        goal={"problem": wp.section5(0.9, periods=2.0).spec, "target": 1e-4, "fast": "pi3",
              "reference": "DOP853", "ratio": 100.0},
        cost={"problem": wp.section5(0.9, periods=2.0).spec, "methods": ["trapezoidal", "pi3"], "n_steps": 1000},
    )
    assert study.Study.from_params(s.as_params()) == s
    out = study.run_study(s)
    assert {p.problem for p in out.points} == {"eps0.9", "building4"}
    md = study.markdown_tables(s, out)
    assert list(md) == sorted(md)  # numbered headings: the report's sorted order is the reading order
    files = study.csv_files(out)
    lines = files["work_precision.csv"].splitlines()
    assert lines[0].split(",")[:3] == ["problem", "method", "setting"] and len(lines) == len(out.points) + 1
    data = study.outcome_data(out)
    import json

    json.dumps(data, allow_nan=False)  # JSON-able, no NaN
    from postint.numeric.workprecision import plots as wplots
    from postint.presentation import plots

    for fig in (wplots.work_precision_figure(out.points, out.titles),
                wplots.error_dt_figure(out.points, out.fits, out.titles, out.periods)):
        assert plots.png_bytes(fig)[:4] == b"\x89PNG"
        plots.close(fig)


def test_scene_declared():
    from postint.report.scenes import MODULES, work_precision

    assert "work_precision" in MODULES
    (scene,) = work_precision.SCENES
    assert scene.name == "work_precision" and set(scene.methods) == {"trapezoidal", "linear_acceleration",
                                                                      "newmark", "pi3", "generalized_alpha",
                                                                      "hht", "pade_33", "pade_44", "pade_55",
                                                                      "pade_mixed_44"}
    assert from_spec(scene.params["goal"]["problem"]).name == "eps0.9"
    assert scene.params["goal"]["target"] == 1e-6 and scene.params["goal"]["ratio"] == 100.0
    assert from_spec(scene.params["goal"]["problem"]).periods == 20.0
