"""The robustness cases (postint.numeric.robustness) for every registered method, at test sizes.

The report scene runs them at full size (1e6 / 1e7 steps); here the same
functions run with 2e4-2e5 steps so that the suite stays fast, and the
references they rely on are themselves checked: the invariant form of A in
exact arithmetic (SymPy on the derived records), the Chebyshev power formula
against repeated multiplication, the MDOF matrix-exponential reference against
a closed form. Each case's measured numbers are judged here, by criteria
written in the test with their reasons, never by the case's own ``passed``;
the orders expected are the derived records' ``order``.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest

from postint.numeric import exact
from postint.numeric import robustness as R
from postint.numeric.convergence import coarser_window
from postint.numeric.robustness.resonance import RESOLVED_ERROR

pytest.importorskip("postint_kernels")

import registry_cases
from repo_paths import ROOT

EPS = np.finfo(float).eps
ALL = registry_cases.names()


def record_order(method: str, **params) -> int:
    """The order of accuracy from the derived record, raised where ``params`` solve its order conditions."""
    from postint.numeric import method_facts

    return method_facts.order(method, params)


#: the issue's figure for the energy-conserving methods: a drift below 1e-9 per 1e6 steps
DRIFT_PER_STEP = 1e-15


# ------------------------------------------------------------ exact facts


def _A_exact(method):
    import sympy as sp

    from postint.symbolic.symbols import Omega, dt, omega, parse, xi

    rec = json.loads((ROOT / "generated" / "derived" / f"{method}.json").read_text())
    A = sp.Matrix([[parse(e) for e in row] for row in rec["A"]]).subs(xi, 0)
    return sp, A, Omega, dt, omega


def _conserves_energy(method) -> bool:
    """A^T diag(1, 1/omega^2) A = diag(1, 1/omega^2) exactly (undamped, at the defaults)."""
    sp, A, Omega, dt, omega = _A_exact(method)
    if A.shape != (2, 2):
        return False
    values = registry_cases.defaults(method)
    A = A.subs({s: sp.Rational(values[s.name]) for s in A.free_symbols if s.name in values})
    D = sp.diag(1, dt**2 / Omega**2)  # 1/omega**2 with omega = Omega/dt
    return sp.simplify(A.T * D * A - D) == sp.zeros(2, 2)


#: the registered methods whose A conserves u^2 + (v/omega)^2 (pi3, trapezoidal; newmark at its defaults)
CONSERVING = [m for m in ALL if _conserves_energy(m)]


@pytest.mark.parametrize("method", ["pi3", "trapezoidal"])
def test_A_conserves_u2_plus_v_over_omega_squared_exactly(method):
    """The premise of the long runs, in exact arithmetic: A^T diag(1, 1/omega^2) A = diag(1, 1/omega^2)
    (section 4: PI3's and the trapezoidal rule's spectral radius is 1 for every dt)."""
    assert method in CONSERVING


def test_linear_acceleration_conserves_another_form():
    """det A = 1 too, but its invariant is u^2 + (v/omega)^2 / (1 - Omega^2/12), not u^2 + (v/omega)^2."""
    sp, A, Omega, dt, omega = _A_exact("linear_acceleration")
    D = sp.diag(1, dt**2 / Omega**2)
    assert sp.simplify(A.T * D * A - D) != sp.zeros(2, 2)
    Q = sp.diag(1, dt**2 / (Omega**2 * (1 - Omega**2 / 12)))
    assert sp.simplify(A.T * Q * A - Q) == sp.zeros(2, 2)
    assert sp.simplify(A.det() - 1) == 0


def test_invariant_form_identity():
    """A^T Q A = det(A) Q for any 2x2 A, with Q = invariant_form(A) (exact in rationals)."""

    rng = np.random.default_rng(7)
    for _ in range(20):
        A = rng.normal(size=(2, 2))
        Q = R.invariant_form(A)
        F = [[Fraction(float(x)) for x in row] for row in A]
        (a, b), (c, d) = F
        QF = [[-c, (a - d) / 2], [(a - d) / 2, b]]  # the form, in rationals
        # the float form is that rational form rounded (a - d rounds once)
        np.testing.assert_allclose(Q, np.array(QF, dtype=float), rtol=EPS, atol=0)
        det = a * d - b * c
        for i in range(2):
            for j in range(2):
                lhs = sum(F[k][i] * QF[k][l] * F[l][j] for k in range(2) for l in range(2))
                assert lhs == det * QF[i][j]


def test_power_formula_against_repeated_multiplication():
    A = np.array([[0.9, 0.43], [-0.41, 0.88]])
    y0 = (1.0, -0.5)
    with mp.workdps(40):
        u, v = R._power_exact(A, y0, 37, 40)
        M = mp.matrix([[mp.mpf(float(x)) for x in row] for row in A])
        y = mp.matrix([mp.mpf(y0[0]), mp.mpf(y0[1])])
        for _ in range(37):
            y = M * y
        assert abs(u - y[0]) < mp.mpf(10) ** -30 and abs(v - y[1]) < mp.mpf(10) ** -30


def test_first_order_reference_against_closed_form():
    """One DOF: M u'' + K u = F sin(nu t) plus initial values, against postint.numeric.exact."""
    M, K = np.array([[2.0]]), np.array([[18.0]])
    h, n = 0.05, 80
    u, v = R.first_order_reference(M, K, None, np.array([4.0]), 1.7, np.array([0.3]), np.array([-0.2]), h, n,
                                   dps=30)
    t = np.arange(n + 1) * h
    us, vs = exact.sine_response(3.0, 1.7, t)
    uh, vh = exact.free_response(3.0, t, 0.3, -0.2)
    ue, ve = 2.0 * us + uh, 2.0 * vs + vh  # F/m = 2
    # both are accurate to rounding (30 digits vs a few ulp of postint.numeric.exact)
    np.testing.assert_allclose(u[:, 0], ue, rtol=0, atol=1e-14)
    np.testing.assert_allclose(v[:, 0], ve, rtol=0, atol=1e-13)


def test_used_matrix_is_the_amplification_matrix():
    """The matrix integrate applies is the one amplification() returns (the same rounding).

    A three-state method starts from the equilibrium acceleration, a0 = -omega**2 u0 with no
    force, so one free step applies the (u, v) rows of A to [u0, v0, -omega**2 u0]: the same
    entries, but the third column enters through one more product and sum (a few ulp)."""
    for m in ALL:
        kern = __import__(f"postint_kernels.{m}", fromlist=["x"])
        Om = np.array([1e-4, 0.3, 3.0, 1e4])
        A = kern.amplification(Om, 1.0)
        first = kern.startup_matrices(Om, 1.0)
        if first:  # a multistep method's first step is its start-up step's
            A = first[0][0]
        if len(kern.STATES) == 2:
            np.testing.assert_array_equal(R.used_matrix(kern, Om, 1.0), A)
        else:
            # (u0, v0) as the full initial state: a0 = -omega**2 u0 (no force), history states 0
            E = np.zeros((Om.size, len(kern.STATES), 2))
            E[:, 0, 0] = E[:, 1, 1] = 1.0
            if "a" in kern.STATES:
                E[:, list(kern.STATES).index("a"), 0] = -Om**2
            want = A[:, :2, :] @ E
            got = R.used_matrix(kern, Om, 1.0)
            scale = np.abs(A[:, :2, :]) @ np.abs(E)
            assert np.all(np.abs(got - want) <= 8 * EPS * scale), m


# ------------------------------------------------------------- the cases


@pytest.mark.parametrize("method", CONSERVING)
def test_free_vibration_energy(method):
    r = R.free_vibration(method, n_steps=20_000, chunk=7_000)
    for row in r["rows"]:
        assert row["finite"]
        # drift grows like n (det A_f - 1): 20 000 steps x ~2 eps, well below 1e-9
        assert row["drift_energy"] < 1e-10, row


def test_free_vibration_linear_acceleration():
    """Conditionally stable: finite below Omega = sqrt(12) with its own invariant conserved;
    above, the run must not silently return inf (the kernel raises)."""
    r = R.free_vibration("linear_acceleration", Omegas=(1e-3, 0.1, 1.0, 10.0, 1e3), n_steps=5_000, chunk=2_000)
    rows = {x["Omega"]: x for x in r["rows"]}
    for om in (1e-3, 0.1, 1.0):
        assert rows[om]["finite"] and rows[om]["drift_invariant"] < 1e-11
        # u^2 + (v/omega)^2 is not its invariant: it oscillates by ~ Omega^2/12 relative
        assert rows[om]["drift_energy"] > om**2 / 24
    for om in (10.0, 1e3):
        assert not rows[om]["stable"] and rows[om]["outcome"].startswith("raised")


def test_free_vibration_dissipative_newmark_decays():
    r = R.free_vibration("newmark", Omegas=(0.1, 1.0, 10.0), n_steps=2_000, chunk=1_000, beta=0.3025, gamma=0.6)
    for row in r["rows"]:
        assert row["finite"] and row["det_minus_1"] < 0  # gamma > 1/2: det A < 1, numerical dissipation
        # dissipation, not growth: the energy only falls, so its drift is at most its whole size
        assert row["drift_energy"] <= 1.0


@pytest.mark.parametrize("method", CONSERVING)
@pytest.mark.parametrize("Omega", [1e-3, 2 * math.pi / 20, 10.0])
def test_det_growth(method, Omega):
    r = R.det_growth(method, Omega, n_steps=200_000, chunk=100_000)
    assert math.isfinite(r["growth_kernel"])
    # the kernel's energy drift stays at the rate over every step
    assert r["max_drift_kernel_E"] <= DRIFT_PER_STEP * r["n_steps"], r
    # the growth the rounded matrix causes is exactly det^n - 1, confirmed in 30 digits
    assert abs(r["growth_exact_Af"] - r["predicted"]) <= 1e-12 * max(1.0, abs(r["predicted"])) + 1e-20
    # the kernels' entries are within ~1 ulp, so det A_f is within a few eps of 1
    assert abs(r["det_ulps"]) <= 4


@pytest.mark.parametrize("method", ALL)
def test_resonance(method):
    # the continuity is read where the method's error is far above the reference's own (1e-13): a tenth
    # order (pade_55) at T/20 is there (1e-13); the steps per period halve until the error at eps = 1 is
    # 100 times that (pade_55 at T/10)
    r = R.resonance_above_rounding(method)
    assert min(row["error_u"] for row in r["rows"]) >= RESOLVED_ERROR or r["dt"] >= 2 * math.pi / 5
    for row in r["rows"]:
        assert row["finite"]
        # the reference against 50-digit eq. (34) and its limit: terms of size omega t <= 40 pi, each
        # rounded a few times, leave 1e-13 of the amplitude with a 100x margin
        assert row["ref_error_u"] <= 1e-13 and row["ref_error_v"] <= 1e-13
    # a 1e-6 change of nu moves the error by ~1e-6 relative; 1e-3 allows for the error's slope in eps
    assert r["continuity"] <= 1e-3


def test_resonance_pi3_two_orders_below_trapezoidal():
    """Section 5's claim at the paper's dt = T/20, at and next to resonance."""
    p = R.resonance("pi3")
    t = R.resonance("trapezoidal")
    for a, b in zip(p["rows"], t["rows"]):
        assert a["error_u"] * 100 <= b["error_u"], (a, b)


@pytest.mark.parametrize("xi", [0.0, 1e-6, 0.05, 1.0, 5.0])
@pytest.mark.parametrize("method", ALL)
def test_damping(method, xi, monkeypatch):
    from postint.numeric import method_facts

    if registry_cases.record(method)["parameters"] and method_facts.stability_limit(method) is None:
        # a conditionally stable family has no limit in its record: the exact scan of its default member
        exact_limit = registry_cases.stability_limit(method)
        monkeypatch.setattr(method_facts, "stability_limit", lambda m, p=None: exact_limit or None)
    adr = registry_cases.record(method)["adr_damped"]
    if xi > 0 and adr["power"] == 0 and adr["coefficient"] == "-xi":
        # a step that ignores damping (OpenSees' CentralDifferenceNoDamping): it does not converge
        # to the damped solution, which the record says (damping error -xi at Omega**0)
        r = R.damping_case(method, xi, per_period=(40, 80, 160))
        assert r["errors"][-1] > 0.5 * xi, r  # the error stays at the damping it leaves out
        return
    per_period = (40, 80, 160)
    r = R.damping_case(method, xi, per_period=per_period)
    limit = method_facts.stability_limit(method)
    # a high order (sixth: quintic_lobatto4) reaches rounding before 160 steps per period, an eighth
    # (pade_44) before 40: move the window coarser (halved, or from an odd coarsest count one less, the
    # ratio 2 kept) while the finest error of u or v is below the rounding floor, the coarsest step kept
    # below the stability limit (the order is read where the method is stable)
    while min(r["errors"][-1], r["errors_v"][-1]) < _rounding_floor(r["per_period"][-1]):
        coarser = coarser_window(per_period)
        if coarser is None or (limit is not None
                               and 2 * math.pi * per_period[0] / (coarser[0] * r["per_period"][0]) >= limit):
            break
        per_period = coarser
        r = R.damping_case(method, xi, per_period=per_period)
    if min(r["errors"][-1], r["errors_v"][-1]) < _rounding_floor(r["per_period"][-1]):
        # a tenth order (pade_55 at xi = 1 and 5: the coarsest window (2, 4, 8) still ends below the floor): the
        # finest pair alone, the two runs of N and 2 N steps a period (N as damping_case counts them, after its
        # scaling by max(1, 2 xi)) with the largest N below twice the window's coarsest whose finer run is above
        # the floor (no coarser a step than the window's coarsest, so stable where it is)
        scale = r["per_period"][0] / per_period[0]
        for N in range(2 * r["per_period"][0] - 1, r["per_period"][0] - 1, -1):
            pair = R.damping_case(method, xi, per_period=(N / scale, 2 * N / scale))
            if min(pair["errors"][-1], pair["errors_v"][-1]) >= _rounding_floor(pair["per_period"][-1]):
                r = pair
                break
    k = record_order(method)
    # observed order at the finest pair, u and v, within 0.3 of the record's: the errors at the finest step
    # are far above rounding and still in the asymptotic range
    assert min(r["errors"][-1], r["errors_v"][-1]) >= _rounding_floor(r["per_period"][-1]), r
    assert abs(r["orders"][-1] - k) <= 0.3 and abs(r["orders_v"][-1] - k) <= 0.3, r
    if registry_cases.record(method)["spectral_radius_infinity"] == "oo" and xi >= 1 and not r["stable"]:
        # an explicit step whose damping is explicit too (OpenSees' CentralDifferenceAlternative takes it
        # on the backward-difference velocity): heavy damping lowers the stability limit below the
        # undamped one, the only one its record states; the orders above are read where it is stable
        assert registry_cases.record(method)["stability_limit"] not in (None, "oo")
    else:
        assert r["stable"]
    assert all(map(math.isfinite, r["errors"] + r["errors_v"]))


def _rounding_floor(steps_per_period, n_periods=2):
    """The smallest relative error an order is read from: rounding adds at most about an ulp a step (in
    practice it grows like sqrt(n) eps), so at 10 n eps it is a small share of the error."""
    return 10 * n_periods * steps_per_period * EPS


def test_damping_newmark_first_order():
    r = R.damping_case("newmark", 0.05, per_period=(40, 80, 160), beta=0.3025, gamma=0.6)
    assert record_order("newmark", beta=0.3025, gamma=0.6) == 1  # gamma != 1/2
    assert abs(r["order"] - 1) <= 0.3 and r["stable"]


@pytest.mark.parametrize("method", ALL)
def test_scale_time(method):
    r = R.scale_time(method, n_steps=100)
    # the same dimensionless problem up to the rounding of Omega = omega dt and of the load (a few ulp
    # each), amplified at most linearly over the steps
    tol = 8 * r["n_steps"] * EPS
    for row in r["rows"]:
        assert row["finite"] and row["diff_u"] <= tol and row["diff_v"] <= tol, row


RATIOS = tuple(10.0**k for k in (-8, -4, -2, 0, 2, 4, 8, 16, 50, 100))


@pytest.mark.parametrize("method", CONSERVING)
def test_scale_step(method):
    r = R.scale_step(method, ratios=RATIOS, n_steps=200)
    for x in r["rows"]:
        # energy-conserving: finite at every dt, energy kept at the rate per step
        assert x["outcome"] == "finite" and x["drift"] <= DRIFT_PER_STEP * r["n_steps"], x
    small = [x for x in r["rows"] if x["ratio"] <= 1e-2]
    for x in small:
        # dt <= T/100 over 200 steps: the forced response is accurate (order 2 or 4)
        assert x["error_forced"] < 1e-2


@pytest.mark.parametrize("method", CONSERVING)
def test_scale_step_huge(method):
    r = R.scale_step(method, ratios=(1e150,), n_steps=10)
    (x,) = r["rows"]
    assert x["outcome"] == "finite" and x["drift"] <= DRIFT_PER_STEP * r["n_steps"], x


def test_scale_step_unstable_method_never_silently_non_finite():
    r = R.scale_step("linear_acceleration", n_steps=200)
    for x in r["rows"]:
        # beyond its stability limit the kernel raises rather than returning inf or NaN
        assert x["outcome"] == "finite" or x["outcome"].startswith("raised"), x


@pytest.mark.parametrize("method", ALL)
def test_scale_load(method):
    r = R.scale_load(method, n_steps=200)
    # the recurrence is linear: u/L equals the L = 1 run up to per-step rounding (an ulp or two of each
    # term, L not a power of two), growing at most linearly
    tol = 8 * r["n_steps"] * EPS
    for x in r["rows"]:
        assert x["finite"] and x["diff_u"] <= tol and x["diff_v"] <= tol, x


@pytest.mark.parametrize("m", CONSERVING)
def test_mdof_cases(m):
    r = R.mdof_small(m, n_steps=100)
    # dt and dt/2 in the asymptotic range (Omega_max <= 0.17): the record's order within 0.3
    assert abs(r["order"] - record_order(m)) <= 0.3, r
    # the sum of single-mode runs: the same per-mode arithmetic, only phi q rounds differently
    assert r["sum_of_modes"] <= 1e-13, r
    d = R.mdof_decades(m, n_dof=5, decades=8.0, n_periods=1.0, dps=30)
    assert d["finite"]
    # the modal error is sum_i phi_i e_i: within the sum of the single-mode errors (plus the
    # reference's rounding, 64 ulp of the amplitude)
    assert d["error_u"] <= d["bound_u"] * (1 + 1e-6) + 64 * EPS, d
    assert d["error_v"] <= d["bound_v"] * (1 + 1e-6) + 64 * EPS, d


def test_nominal_order_bad_method():
    with pytest.raises(ValueError, match="method"):
        R.nominal_order("rk4")


#: the dissipative parameter choices the report runs by name (section 5's and the stiff scene's rows)
DISSIPATIVE = [("generalized_alpha", {"rho_inf": 0.8}), ("generalized_alpha", {"rho_inf": 0.5}),
               ("hht", {"alpha": -0.1}), ("newmark", {"beta": 0.3025, "gamma": 0.6}), ("bathe", {})]


@pytest.mark.parametrize("method,params", DISSIPATIVE)
def test_free_vibration_dissipative_decay_as_the_amplification_predicts(method, params):
    r = R.free_vibration(method, Omegas=(1e-3, 0.01, 0.1, 1.0, 10.0), n_steps=20_000, chunk=7_000, **params)
    rows = {x["Omega"]: x for x in r["rows"]}
    for x in rows.values():
        assert x["finite"] and x["stable"], x
        # the principal mode's log amplitude falls by n ln|lambda| of the kernel's A: rounding of the
        # entries moves ln|lambda| by cond(V) eps ||A|| (Bauer-Fike, scaled states) and the run adds about
        # an ulp a step, 1e-15
        assert x["decay_error"] <= x["decay_tol"], x
        assert x["decay_tol"] <= 1e-13 * x["decay_steps"][1], x  # the bound is a few ulp a step, not vacuous
    # numerical damping, not just no growth: at Omega = 0.1 the decay is far above the tolerance
    assert rows[0.1]["log_decay"] < -1e3 * rows[0.1]["decay_tol"], rows[0.1]
    for om in (0.01, 0.1):
        x = rows[om]
        if x["adr_record"] is not None:
            # the record's leading adr term c Omega**p: the next term is about Omega**2 smaller, 10 Omega**2
            # allows for its constant; plus the measurement's own relative error
            tol = 10 * om**2 + x["decay_tol"] / abs(x["log_decay_predicted"])
            assert abs(x["adr_measured"] / x["adr_record"] - 1) <= tol, x

