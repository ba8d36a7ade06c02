"""postint.advise: the largest step per method, checked against the kernels and by simulation.

Every test that concerns "a method" walks ``postint_kernels.METHODS``; a
three-state method (Newmark written in u, v, a) and a method that turns
unstable at a small Omega are built here to exercise what the registry does
not have yet.
"""

from __future__ import annotations

import functools
import importlib
import json
import math
import subprocess
import sys
import types

import numpy as np
import pytest

import postint_kernels
from derivations.registry import METHODS as REGISTRY
from postint.advise import NoStepError, advise, inputs, response, simulate
from postint.advise import __main__ as cli
from postint.advise.search import Evaluator
from postint.numeric import exact

METHODS = tuple(postint_kernels.METHODS)
#: the methods that integrate the undamped equation whatever xi (the registry's expected={"damping": "ignored"}):
#: on these damped problems no step meets a tolerance (test_a_step_without_damping_gets_no_advice)
IGNORE_DAMPING = tuple(n for n in METHODS if REGISTRY[n].expected.get("damping") == "ignored")
DAMPED = tuple(n for n in METHODS if n not in IGNORE_DAMPING)
BINDINGS = {"steady", "transient", "stability", "resonance"}

#: the issue's example, with a shorter duration for the simulations (the drift's worst time, 1/(xi omega), is 1.25 s)
EXAMPLE = dict(modes=(0.5, 40.0), load=(1.8, 2.2), xi=0.02, duration=60.0, tol=1e-3)
TRANSIENT_BOUND = dict(modes=(0.5, 40.0), load=(1.8, 2.2), xi=0.02, duration=20.0, tol=1e-3)
#: the load band at the top of the mode band: the resonant modes' steady-state error binds
STEADY_BOUND = dict(modes=(0.5, 10.0), load=(8.0, 12.0), xi=0.05, duration=20.0, tol=1e-3)


def _key(d):
    return tuple(sorted(d.items()))


@functools.cache
def _advice(method: str, key) -> dict:
    return advise(**dict(key), methods=[method], timing=False)["methods"][method]


def advice(method, problem):
    return _advice(method, _key(problem))


def method(name):
    return inputs.methods_from([name])[0]


# ----------------------------------------------------------------- the kernels' transfer functions


@pytest.mark.parametrize("name", METHODS)
def test_transfer_function_is_the_kernels_transfer_ratio(name):
    """|H_u/H_u*| from A and B (any n) equals the kernel's transfer_ratio (eqs. 25-27, undamped)."""
    m = method(name)
    kern = importlib.import_module(f"postint_kernels.{name}")
    dt = 0.1
    omega = np.array([0.5, 3.0, 9.0])
    T = response.transfer(m.amplification(omega * dt, dt, np.zeros(3)), m.load_matrix(omega * dt, dt, np.zeros(3)),
                          m.samples, dt)
    eps = np.array([0.2, 0.7, 1.3, 2.5])
    nu = eps[None, :] * omega[:, None]
    ratio = np.abs(T(nu) * response.exact_factor(omega[:, None], 0.0, nu))
    ref = np.array([kern.transfer_ratio(eps, O) for O in omega * dt])
    # both are double-precision evaluations of the same rational function: agreement to rounding
    assert np.max(np.abs(ratio / ref - 1)) < 1e-11


@pytest.mark.parametrize("name", METHODS)
def test_numerical_natural_frequency_is_resonance_eps(name):
    """arg(principal root)/dt = eps(Omega) omega: the spurious resonance of eqs. (30)-(31)."""
    m = method(name)
    kern = importlib.import_module(f"postint_kernels.{name}")
    dt = 0.05
    omega = np.array([1.0, 4.0, 12.0])
    se = response.step_errors(m, omega, np.zeros(3), dt, (0.5, 1.0), 1.0)
    # eigenvalues of a 2x2 (3x3) of unit modulus: a few ulps of the angle, divided by Omega >= 0.05
    assert np.allclose(se.natural / omega, kern.resonance_eps(omega * dt), rtol=1e-12, atol=1e-12)


def test_peaks_are_found_where_a_grid_misses_them():
    """A narrow resonance (xi = 1e-4): the solved peaks reach a dense scan's maximum; the band grid alone does not."""
    m = method("trapezoidal")
    omega, xi, dt, band = np.array([1.93, 2.0, 2.07]), 1e-4, 0.05, (1.8, 2.2)
    se = response.step_errors(m, omega, np.full(3, xi), dt, band, 10.0)
    T = response.transfer(m.amplification(omega * dt, dt, np.full(3, xi)), m.load_matrix(omega * dt, dt, np.full(3, xi)),
                          m.samples, dt)
    dense = np.linspace(*band, 1_000_001)
    brute = np.array([response.steady_error(T.subset([j]), omega[j:j + 1], np.full(1, xi), dense[None, :]).max()
                      for j in range(3)])
    grid = response.steady_error(T, omega, np.full(3, xi), np.broadcast_to(np.linspace(*band, 17), (3, 17))).max(-1)
    # the dense scan samples the peak (width ~ xi omega = 2e-4) every 4e-7: within 1e-5 of its top
    assert np.all(se.steady >= brute * (1 - 1e-5))
    assert np.all(grid < 0.5 * brute)  # control: a grid of the band misses the narrow peaks


# ----------------------------------------------------------------- the advice for every registered method


@pytest.mark.parametrize("name", DAMPED)
def test_advice_is_the_boundary_of_the_tolerance(name):
    """The advised dt meets tol, every smaller step does, a step 0.1 % larger does not."""
    a = advice(name, EXAMPLE)
    assert a["dt"] is not None and a["dt"] > 0 and a["binding"] in BINDINGS
    p = inputs.problem(**EXAMPLE)
    ev = Evaluator(method(name), p)
    assert ev(a["dt"]).error <= EXAMPLE["tol"]
    for f in (0.05, 0.3, 0.55, 0.8, 0.97):
        assert ev(a["dt"] * f).error <= EXAMPLE["tol"], f
    assert ev(a["dt"] * 1.001).error > EXAMPLE["tol"]
    assert a["steps_per_second"] == pytest.approx(1 / a["dt"])
    assert a["error"] <= EXAMPLE["tol"]


@pytest.mark.parametrize("name", DAMPED)
def test_advice_has_no_spurious_resonance_and_is_stable(name):
    a = advice(name, EXAMPLE)
    p = inputs.problem(**EXAMPLE)
    se = Evaluator(method(name), p)(a["dt"])
    assert se.stable and not np.any(se.refused)
    outside = ~response.resonant(se.omega, se.xi, p.load)
    nat = se.natural[outside]
    assert np.all((nat < p.load[0]) | (nat > p.load[1]))


def test_recommendation_is_the_cheapest():
    r = advise(**EXAMPLE)
    assert set(r["methods"]) == set(METHODS)
    best = r["methods"][r["recommended"]]
    costs = [v["cost_per_second"] for v in r["methods"].values() if v["dt"] is not None]
    assert best["dt"] is not None and best["cost_per_second"] <= 1.10 * min(costs)
    for k, v in r["methods"].items():
        assert v["ns_per_step"] > 0 and v["samples_per_step"] >= v["new_samples_per_step"] >= 1
        if v["dt"] is None:  # no step meets tol (a method that ignores damping): no rate, no cost
            assert k in IGNORE_DAMPING and v["steps_per_second"] is None, (k, v)
            continue
        assert v["cost_per_second"] == pytest.approx(v["ns_per_step"] * 1e-9 * v["steps_per_second"])
    json.dumps(r, allow_nan=False)  # the result is JSON as it stands


# ----------------------------------------------------------------- validated by simulation


def _spanning(a, problem):
    lo, hi = problem["modes"]
    nlo, nhi = problem["load"]
    pts = list(np.geomspace(lo, hi, 7)) + [a["worst_mode"], nlo, 0.5 * (nlo + nhi), nhi]
    return np.unique([w for w in pts if lo <= w <= hi])


def _loads(a, problem):
    nlo, nhi = problem["load"]
    return [nlo, 0.5 * (nlo + nhi), nhi, a["worst_load"]]


def _simulated(m, a, problem, dt):
    """Largest simulated error over modes spanning the band, harmonic and multi-harmonic loads in it."""
    omega = _spanning(a, problem)
    xi, T = problem["xi"], problem["duration"]
    nlo, nhi = problem["load"]
    single = max(float(simulate.forced_error(m, omega, xi, dt, T, [(1.0, nu)]).max()) for nu in _loads(a, problem))
    multi = float(simulate.forced_error(m, omega, xi, dt, T,
                                        [(1.0, nlo), (0.6j, 0.5 * (nlo + nhi)), (0.4, nhi)]).max())
    return single, multi


def _binding_source(m, a, problem, dt):
    """The simulated error of the source that binds: the forced response at the worst mode and load
    (steady), or the worst mode's free vibration (transient: the free vibration a load switched on excites).

    Two witnesses, the larger is returned: the source that binds at the advised step (``a``'s worst mode and
    load), and the one the bound finds worst at ``dt`` itself (its band refined). They differ where the worst
    mode moves with the step (a tenth-order method at Omega > 2, whose error at one mode is not monotone in dt)."""
    xi, T = problem["xi"], problem["duration"]

    def simulated(binding, mode, load):
        if binding == "steady":
            return float(simulate.forced_error(m, [mode], xi, dt, T, [(1.0, load)])[0])
        return float(simulate.free_error(m, [mode], xi, dt, T)[0])

    ev = Evaluator(m, inputs.problem(**problem))
    at = ev(dt)
    if ev.refine_band(at):
        at = ev(dt)
    w = at.worst
    past = "steady" if at.steady[w] >= at.transient[w] else "transient"
    return max(simulated(a["binding"], a["worst_mode"], a["worst_load"]),
               simulated(past, float(at.omega[w]), float(at.steady_nu[w])))


#: how much the binding source's error must grow past the advised dt to exceed tol: the advice is not
#: needlessly conservative by more than this factor in error (1.25 dt for a second-order method)
GROWTH = 1.25**2


@pytest.mark.parametrize("problem", [TRANSIENT_BOUND, STEADY_BOUND], ids=["transient-bound", "steady-bound"])
@pytest.mark.parametrize("name", DAMPED)
def test_simulated_error_within_tol_at_dt_and_beyond_it_past_dt(name, problem):
    m = method(name)
    a = advice(name, problem)
    tol = problem["tol"]
    single, multi = _simulated(m, a, problem, a["dt"])
    assert single <= tol and multi <= tol
    assert a["binding"] in ("steady", "transient")
    # the source that binds exceeds tol once its error has grown GROWTH times, at GROWTH**(1/k) dt for a
    # method of order k (1.25 dt from the second order up): the bound (steady + transient, each at
    # least half of it where it binds) is not needlessly conservative; a first-order method's error
    # grows only 1.25 times at 1.25 dt
    assert _binding_source(m, a, problem, GROWTH ** (1 / min(m.order, 2)) * a["dt"]) > tol


def test_which_source_binds():
    """The problems above bind as their names say, for every registered method."""
    for name in DAMPED:
        assert advice(name, TRANSIENT_BOUND)["binding"] == "transient"
        assert advice(name, STEADY_BOUND)["binding"] == "steady"


@pytest.mark.parametrize("name", DAMPED)
def test_search_uses_the_order_of_the_record(name):
    """The bound falls as dt**k at small steps, k the record's order at the method's parameters."""
    m = method(name)
    ev = Evaluator(m, inputs.problem(**EXAMPLE))
    dt = advice(name, EXAMPLE)["dt"]
    slope = math.log(ev(dt / 4).error / ev(dt / 8).error) / math.log(2)
    # the drift term dominates: its leading power is the order; the next term is O(dt) smaller
    assert slope == pytest.approx(m.order, abs=0.05)


@pytest.mark.parametrize("name", IGNORE_DAMPING)
def test_a_step_without_damping_gets_no_advice(name):
    """A step that ignores xi (OpenSees' CentralDifferenceNoDamping) is off by the damping's effect at any
    dt: on a damped problem the advisor finds no step within tol and says so, naming its error bound."""
    with pytest.raises(NoStepError, match=f"closest: {name}, whose error bound is at best"):
        advise(**EXAMPLE, methods=[name], timing=False)


def _shear_building(n=20, k=400.0):
    from postint.numeric.models import chain

    return chain(np.full(n, k), np.ones(n))


def test_structure_modes_with_rayleigh_damping_simulated():
    """(M, K, cutoff): the modes up to the cut-off, Rayleigh damped; every one within tol at the advised dt."""
    M, K = _shear_building()
    w = np.sqrt(np.linalg.eigvalsh(K))
    a0, a1 = 2 * 0.02 * w[0] * w[1] / (w[0] + w[1]), 2 * 0.02 / (w[0] + w[1])
    cutoff = 0.5 * (w[9] + w[10])
    r = advise(modes=(M, K, cutoff), load=(4.0, 6.0), tol=1e-3, duration=10.0, rayleigh=(a0, a1),
               methods=["trapezoidal", "pi3"], timing=False)
    assert len(r["inputs"]["modes"]["omega"]) == 10
    for label, a in r["methods"].items():
        omega = np.asarray(r["inputs"]["modes"]["omega"])
        xi = a0 / (2 * omega) + a1 * omega / 2
        m = method(label)
        errs = [simulate.forced_error(m, omega, xi, a["dt"], 10.0, [(1.0, nu)]).max() for nu in (4.0, 5.0, 6.0, a["worst_load"])]
        assert max(errs) <= 1e-3


# ----------------------------------------------------------------- resonance: the reading


def test_undamped_mode_in_the_load_band_is_reported_naming_xi():
    with pytest.raises(ValueError, match=r"xi: the mode at .* inside the load band"):
        advise(modes=(0.5, 40.0), load=(1.8, 2.2), tol=1e-3, duration=10.0, methods=["pi3"])
    M, K = _shear_building(5, 1.0)
    w = np.sqrt(np.linalg.eigvalsh(K))
    with pytest.raises(ValueError, match="xi"):
        advise(modes=(M, K, np.inf), load=(w[2] - 0.01, w[2] + 0.01), tol=1e-3, duration=10.0, methods=["pi3"])


def test_resonant_mode_keeps_its_numerical_resonance_in_the_band():
    """A mode inside the load band: its numerical resonance is in the band too and is not refused;
    the steady-state error at the peak judges the shift (it is ~ |1 - eps| / xi there)."""
    M, K = _shear_building(3, 1.0)
    w = np.sqrt(np.linalg.eigvalsh(K))
    load = (w[1] * 0.95, w[1] * 1.05)
    xi = 0.02
    r = advise(modes=(M, K, np.inf), load=load, tol=1e-3, duration=20.0, xi=xi, methods=["trapezoidal"], timing=False)
    a = r["methods"]["trapezoidal"]
    se = Evaluator(method("trapezoidal"), inputs.problem_of(r["inputs"]))(a["dt"])
    assert load[0] <= se.natural[1] <= load[1] and not se.refused[1]
    assert a["binding"] == "steady" and a["worst_mode"] == pytest.approx(w[1])
    eps = se.natural[1] / (w[1] * math.sqrt(1 - xi**2))  # against the exact damped frequency
    # near resonance H_u/H_u* - 1 ~ (omega_h**2 - omega**2) / (2 i xi omega**2): |1 - eps| / xi to leading order
    assert a["steady_error"] == pytest.approx(abs(1 - eps) / xi, rel=0.05)


def test_spurious_resonance_entering_the_band_is_refused():
    """A mode outside the load band whose numerical resonance is inside it: refused, and the steady-state
    error there is at least 1, so the refusal and the error agree."""
    m = method("trapezoidal")
    omega, xi, load = np.array([2.5]), np.array([0.01]), (1.8, 2.2)
    lo, hi = 0.1, 2.0  # bisect dt for a numerical natural frequency of 2.0 rad/s, inside the band
    for _ in range(60):
        dt = 0.5 * (lo + hi)
        nat = response.step_errors(m, omega, xi, dt, load, 10.0).natural[0]
        lo, hi = (dt, hi) if nat > 2.0 else (lo, dt)
    se = response.step_errors(m, omega, xi, dt, load, 10.0)
    assert se.natural[0] == pytest.approx(2.0) and se.refused[0] and se.error == math.inf
    assert se.steady[0] >= 1.0
    small = response.step_errors(m, omega, xi, 0.01, load, 10.0)
    assert not small.refused[0] and small.natural[0] > load[1]  # control: a small step keeps it outside


# ----------------------------------------------------------------- stability


@pytest.mark.parametrize("name", METHODS)
def test_stability_check_agrees_with_the_record(name):
    """The spectral radius test (what the search uses) flips at the record's stability limit (read by
    postint.numeric.method_facts at the method's parameters)."""
    m = method(name)
    limit = m.stability_limit
    dt = 0.01
    if limit is None:
        # a family whose stability the derivation does not decide in closed form (three states: a cubic
        # characteristic polynomial; or conditions that are sufficient only and fail at the defaults) has
        # no limit to agree with; then the check must agree with the spectral radius of the record's exact
        # A at the defaults, evaluated here in 30 digits
        _stability_check_agrees_with_the_records_A(name, m, dt)
        return
    if math.isinf(limit):
        for xi in (0.0, 0.05):
            se = response.step_errors(m, np.geomspace(1, 1e6, 7) / dt, np.full(7, xi), dt, (0.0, 1.0), 1.0)
            assert se.stable
        return
    below = response.step_errors(m, np.array([limit * (1 - 1e-6) / dt]), np.zeros(1), dt, (0.0, 1.0), 1.0)
    above = response.step_errors(m, np.array([limit * (1 + 1e-6) / dt]), np.zeros(1), dt, (0.0, 1.0), 1.0)
    assert below.stable and not above.stable


def _stability_check_agrees_with_the_records_A(name, m, dt):
    import mpmath
    import sympy as sp

    from postint.numeric import method_facts
    from postint.symbolic import symbols as S

    rec = method_facts.record(name)
    undecided = rec["stability_method"].startswith("not decided") or not rec.get("stability_conditions_exact", True)
    # or a conditionally stable family whose limit depends on its parameters (newmark_explicit's
    # sqrt(2/gamma)): the record's conditions decide each member, its limit has no number
    parametric = rec.get("stability_limit") is None and bool(rec["parameters"])
    assert undecided or parametric, f"{name}: the record decides stability but gives no limit at its defaults"
    defaults = {S.BY_NAME[k]: sp.nsimplify(v) for k, v in method_facts.parameters(rec).items()}
    A = sp.Matrix([[S.parse(e) for e in row] for row in rec["A"]]).subs(defaults)
    Omegas = np.geomspace(1e-2, 1e6, 17)
    for xi in (0.0, 0.05):
        f = sp.lambdify((S.Omega, S.dt), A.subs(S.xi, sp.nsimplify(xi)), "mpmath")
        with mpmath.workdps(30):
            rho = [max(abs(z) for z in mpmath.eig(mpmath.matrix(f(mpmath.mpf(W), mpmath.mpf(dt))))[0]) for W in Omegas]
        for W, r in zip(Omegas, rho):
            se = response.step_errors(m, np.array([W / dt]), np.full(1, xi), dt, (0.0, 1.0), 1.0)
            # 1e-9: response.RHO_TOL, the kernels' A is accurate to about an ulp
            assert se.stable == (r <= 1 + response.RHO_TOL), (name, xi, W, float(r))


def test_stability_check_where_the_record_is_silent():
    """newmark at beta = 1/6, gamma = 1/2: its record has no number for the limit (the family's limit depends
    on the parameters), yet the spectral radius flips at the limit of linear_acceleration, the same method."""
    m = inputs.methods_from([("newmark", {"beta": 1 / 6, "gamma": 0.5})])[0]
    assert m.stability_limit is None
    limit = method("linear_acceleration").stability_limit
    assert 3 < limit < 4  # 2 sqrt(3), read from that record
    dt = 0.01
    assert response.step_errors(m, np.array([limit * (1 - 1e-6) / dt]), np.zeros(1), dt, (0.0, 1.0), 1.0).stable
    assert not response.step_errors(m, np.array([limit * (1 + 1e-6) / dt]), np.zeros(1), dt, (0.0, 1.0), 1.0).stable


def _wrapped(name, base, amplification=None, integrate=None):
    """A kernel module built from another, for methods the registry does not have."""
    mod = types.ModuleType(f"postint_kernels.{name}")
    mod.SAMPLES, mod.PARAMS = base.SAMPLES, {}
    mod.amplification = amplification or base.amplification
    mod.load_matrix = base.load_matrix
    mod.integrate = integrate or base.integrate
    return mod


@pytest.fixture
def register(monkeypatch):
    def add(mod):
        name = mod.__name__.rsplit(".", 1)[1]
        monkeypatch.setitem(sys.modules, mod.__name__, mod)
        monkeypatch.setattr(postint_kernels, name, mod, raising=False)
        monkeypatch.setattr(postint_kernels, "METHODS", tuple(postint_kernels.METHODS) + (name,))
        return name

    return add


def test_search_honours_a_stability_limit(register):
    """A method that turns unstable above Omega = 0.02 (spectral radius 1.5 there, the trapezoidal rule
    below): the advice stops there, bound by stability, though the tolerance would allow more."""
    trap = postint_kernels.trapezoidal

    def amplification(Omega, dt, *, xi=0.0):
        A = trap.amplification(Omega, dt, xi=xi)
        grow = np.where(np.asarray(Omega, dtype=float) > 0.02, 1.5, 1.0)
        return A * grow[..., None, None]

    name = register(_wrapped("unstable_above", trap, amplification))
    r = advise(modes=(0.5, 40.0), load=(1.8, 2.2), xi=0.02, duration=1.0, tol=0.5, methods=[name], timing=False)
    a = r["methods"][name]
    assert a["binding"] == "stability"
    assert a["Omega_max"] == pytest.approx(0.02, rel=1e-4)


def test_search_names_a_resonance_that_jumps_into_the_band(register):
    """A method whose principal root jumps above Omega = 0.3 to a rotation by 2.0 dt (a numerical natural
    frequency of 2 rad/s, inside the load band): the advice stops there and names the resonance."""
    trap = postint_kernels.trapezoidal

    def amplification(Omega, dt, *, xi=0.0):
        Omega = np.asarray(Omega, dtype=float)
        A = np.array(trap.amplification(Omega, dt, xi=xi))
        w = Omega / dt
        th = 2.0 * dt
        c, s = np.cos(th), np.sin(th)
        rot = np.stack([np.stack([np.full_like(w, c), s / w], -1), np.stack([-s * w, np.full_like(w, c)], -1)], -2)
        return np.where((Omega > 0.3)[..., None, None], rot, A)

    name = register(_wrapped("jumps_into_band", trap, amplification))
    r = advise(modes=(5.0, 6.0), load=(1.8, 2.2), duration=1.0, tol=0.5, methods=[name], timing=False)
    a = r["methods"][name]
    assert a["binding"] == "resonance"
    assert a["Omega_max"] == pytest.approx(0.3, rel=1e-4)


# ----------------------------------------------------------------- any number of states


def _newmark_uva(beta=0.25, gamma=0.5):
    """Newmark's method with states (u, v, a), a_{n+1} from equilibrium at t_{n+1}: same principal roots as
    the two-state method, and an extra root 0."""

    def parts(Omega, dt, xi):
        Omega, dt, xi = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (Omega, dt, xi)))
        w = Omega / dt
        L = np.zeros(Omega.shape + (3, 3))
        R = np.zeros(Omega.shape + (3, 3))
        L[..., 0, 0] = L[..., 1, 1] = L[..., 2, 2] = 1.0
        L[..., 0, 2] = -beta * dt**2
        L[..., 1, 2] = -gamma * dt
        L[..., 2, 0] = w**2
        L[..., 2, 1] = 2 * xi * w
        R[..., 0, 0] = R[..., 1, 1] = 1.0
        R[..., 0, 1] = dt
        R[..., 0, 2] = (0.5 - beta) * dt**2
        R[..., 1, 2] = (1 - gamma) * dt
        return L, R

    def amplification(Omega, dt, *, xi=0.0):
        L, R = parts(Omega, dt, xi)
        return np.linalg.solve(L, R)

    def load_matrix(Omega, dt, *, xi=0.0):
        L, _ = parts(Omega, dt, xi)
        b = np.zeros(L.shape[:-1] + (2,))
        b[..., 2, 1] = 1.0  # f_{n+1} enters the equilibrium at t_{n+1}; the sample at 0 has weight 0
        return np.linalg.solve(L, b)

    def integrate(omega, dt, n_steps, force, *, u0=0.0, v0=0.0, xi=0.0):
        scalar = np.ndim(omega) == 0
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        xi = np.broadcast_to(np.asarray(xi, dtype=float), omega.shape)
        t = np.arange(n_steps + 1) * dt
        if callable(force):
            f = np.asarray(force(t))
            f = np.broadcast_to(f[:, None] if f.ndim == 1 else f, (t.size, omega.size))
        else:
            f = np.asarray(force)
            f = np.broadcast_to(np.concatenate([f[:1, 0], f[:, 1]])[:, None], (t.size, omega.size))
        A = amplification(omega * dt, dt, xi=xi)
        b = load_matrix(omega * dt, dt, xi=xi)[..., 1]
        y = np.zeros((t.size, omega.size, 3), dtype=np.result_type(f, float))
        u0 = np.broadcast_to(u0, omega.shape)
        v0 = np.broadcast_to(v0, omega.shape)
        y[0] = np.stack([u0, v0, f[0] - 2 * xi * omega * v0 - omega**2 * u0], -1)
        for i in range(n_steps):
            y[i + 1] = np.einsum("mij,mj->mi", A, y[i]) + b * f[i + 1][:, None]
        u, v = y[..., 0], y[..., 1]
        return (t, u[:, 0], v[:, 0]) if scalar else (t, u, v)

    mod = types.ModuleType("postint_kernels.newmark_uva")
    mod.SAMPLES, mod.PARAMS, mod.STATES = (0.0, 1.0), {}, ("u", "v", "a")
    mod.amplification, mod.load_matrix, mod.integrate = amplification, load_matrix, integrate
    return mod


def test_three_state_method(register):
    """n = 3: the same advice as the two-state trapezoidal rule (same transfer function of u, same principal
    roots), and the simulation at its step is within tol."""
    name = register(_newmark_uva())
    problem = dict(modes=(0.5, 10.0), load=(1.8, 2.2), xi=0.02, duration=5.0, tol=1e-3)
    r = advise(**problem, methods=[name, "trapezoidal"], timing=False)
    a3, a2 = r["methods"][name], r["methods"]["trapezoidal"]
    assert a3["states"] == 3 and a2["states"] == 2
    assert a3["dt"] == pytest.approx(a2["dt"], rel=1e-4)  # the search's bracket is 1e-5 wide
    assert a3["binding"] == a2["binding"]
    m = method(name)
    omega = np.array([0.5, 2.0, a3["worst_mode"], 10.0])
    e = max(simulate.forced_error(m, omega, 0.02, a3["dt"], 5.0, [(1.0, nu)]).max() for nu in (1.8, 2.2))
    assert e <= 1e-3


# ----------------------------------------------------------------- bad input


BAD = [
    (dict(modes=()), "modes is empty"),
    (dict(modes=(1.0,)), "modes must be a"),
    (dict(modes=(40.0, 0.5)), "modes band .* inverted"),
    (dict(modes=(2.0, 2.0)), "modes band .* empty"),
    (dict(modes=(0.0, 2.0)), "modes band .* low must be > 0"),
    (dict(load=(2.2, 1.8)), "load band .* inverted"),
    (dict(load=(2.0, 2.0)), "load band .* empty"),
    (dict(load=(-1.0, 2.0)), "load band .* >= 0"),
    (dict(tol=0.0), "tol must be > 0 and < 1"),
    (dict(tol=1.0), "tol must be > 0 and < 1"),
    (dict(tol=-1e-3), "tol must be > 0 and < 1"),
    (dict(tol=float("nan")), "tol must be finite"),
    (dict(duration=0.0), "duration must be > 0"),
    (dict(duration=-5.0), "duration must be > 0"),
    (dict(xi=-0.1), "xi must be >= 0"),
    (dict(methods=["nope"]), "methods: unknown method 'nope'"),
    (dict(methods=[("newmark", {"alpha": 0.1})]), "methods: newmark has no parameter 'alpha'"),
    (dict(methods=[]), "methods is empty"),
    (dict(rayleigh=(0.1, 0.01), xi=0.02), "either xi or rayleigh"),
]


@pytest.mark.parametrize("change,message", BAD, ids=[m for _, m in BAD])
def test_bad_input_names_the_argument(change, message):
    kw = {**EXAMPLE, "methods": ["pi3"], **change}
    with pytest.raises((ValueError, TypeError), match=message):
        advise(**kw, timing=False)


def test_no_step_meets_tol_names_the_closest_method():
    with pytest.raises(NoStepError, match=r"tol = 1e-13: no step .* closest: \w+, whose error bound is at best") as exc:
        advise(modes=(0.5, 40.0), load=(1.8, 2.2), xi=0.02, duration=600.0, tol=1e-13,
               methods=["trapezoidal", "pi3"], timing=False)
    res = exc.value.result
    assert all(v["dt"] is None and v["closest"]["error"] > 1e-13 for v in res["methods"].values())


# ----------------------------------------------------------------- command line, figure, run side


def test_command_line_example(capsys):
    assert cli.main(["--modes", "0.5:40", "--load", "1.8:2.2", "--xi", "0.02", "--duration", "60", "--tol", "1e-3"]) == 0
    out = capsys.readouterr().out
    for name in METHODS:
        assert any(line.startswith(name + " ") for line in out.splitlines())
    assert "recommended:" in out


def test_command_line_json_and_hz(capsys):
    args = ["--modes", "0.1:6", "--load", "0.3:0.35", "--hz", "--xi", "0.02", "--duration", "60", "--tol", "1e-3",
            "--methods", "pi3", "newmark(beta=0.3025,gamma=0.6)", "--json"]
    assert cli.main(args) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["inputs"]["modes"] == pytest.approx([0.1 * 2 * math.pi, 6 * 2 * math.pi])
    assert set(r["methods"]) == {"pi3", "newmark(beta=0.3025, gamma=0.6)"}


@pytest.mark.parametrize("args,word", [
    (["--tol", "0"], "tol"), (["--duration", "-1"], "duration"), (["--modes", "40:0.5"], "modes"),
    (["--load", "2"], "load"), (["--methods", "nope"], "methods"),
])
def test_command_line_bad_input(capsys, args, word):
    base = {"--modes": "0.5:40", "--load": "1.8:2.2", "--xi": "0.02", "--duration": "60", "--tol": "1e-3"}
    base.update(dict(zip(args[::2], args[1::2])))
    assert cli.main([x for kv in base.items() for x in kv]) == 2
    assert word in capsys.readouterr().err


def test_figure(tmp_path):
    from postint.advise import figure

    r = advise(**EXAMPLE, methods=["trapezoidal", "pi3"], timing=False)
    path = tmp_path / "advise.png"
    figure.plot(r, path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    curves = figure.curves(r)
    for label, (dts, e) in curves.items():  # the bound rises through the tolerance at the advised step
        dt = r["methods"][label]["dt"]
        assert np.all(e[dts < dt * 0.999] <= EXAMPLE["tol"]) and np.all(e[dts > dt * 1.001] > EXAMPLE["tol"])


def test_run_side_needs_no_sympy():
    code = ("import sys; from postint.advise import advise; "
            "advise(modes=(0.5, 40), load=(1.8, 2.2), xi=0.02, duration=60, tol=1e-3, timing=False); "
            "print('sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_structure_rigid_body_modes_are_left_out():
    """A free-free chain: its rigid-body mode (omega = 0) is not a mode to resolve; a cut-off below every
    elastic mode is an error naming it."""
    K = np.array([[1.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    r = advise(modes=(np.eye(3), K, np.inf), load=(0.1, 0.2), xi=0.02, duration=10.0, tol=1e-3,
               methods=["pi3"], timing=False)
    assert r["inputs"]["modes"]["omega"] == pytest.approx([1.0, math.sqrt(3.0)])
    with pytest.raises(ValueError, match=r"modes: no elastic mode of .* cutoff = 0.5"):
        advise(modes=(np.eye(3), K, 0.5), load=(0.1, 0.2), xi=0.02, duration=10.0, tol=1e-3, methods=["pi3"])


def test_table_has_a_stability_column_and_a_conditional_recommendation_has_a_caveat(capsys):
    """Every row says how the method is stable, from its record; recommending a conditionally stable
    method comes with the caveat (its limit, and the mode above which the advised step is unstable)."""
    from postint.advise import table
    from postint.numeric import method_facts

    r = advise(**EXAMPLE, timing=False)
    text = table.text(r)
    head = next(ln for ln in text.splitlines() if ln.startswith("method"))
    assert "stability" in head.split()
    for label, v in r["methods"].items():
        row = next(ln for ln in text.splitlines() if ln.startswith(label + " "))
        lim = method_facts.stability_limit(v["method"], v["params"]) if hasattr(method_facts, "stability_limit") else None
        if v["unconditionally_stable"]:
            assert "unconditional" in row, row
        else:
            assert "Omega <=" in row or "conditional" in row, row
            if lim is not None and math.isfinite(lim):
                assert f"{lim:.4g}" in row, (row, lim)
    conditional = [k for k, v in r["methods"].items() if v["unconditionally_stable"] is False and v["dt"]]
    assert conditional, "the example should include a conditionally stable method"
    for name in conditional:  # recommended alone, each gets the caveat naming its limit and the mode
        one = advise(**EXAMPLE, methods=[name], timing=False)
        v = one["methods"][name]
        assert one["caveat"] and "conditionally stable" in one["caveat"], one["caveat"]
        assert f"{v['stability_limit_Omega']:.4g}" in one["caveat"]
        assert f"{v['stability_limit_Omega'] / v['dt']:.4g} rad/s" in one["caveat"]
        assert "caveat:" in table.text(one)
    uncond = next(k for k, v in r["methods"].items() if v["unconditionally_stable"])
    assert advise(**EXAMPLE, methods=[uncond], timing=False)["caveat"] is None


def test_figure_has_one_legend_entry_per_visible_curve_in_distinct_styles():
    import matplotlib

    matplotlib.use("Agg")
    from postint.advise import figure

    r = advise(**EXAMPLE, timing=False)
    fig = figure.plot(r)
    ax = fig.axes[0]
    lines = [ln for ln in ax.get_lines() if not ln.get_label().startswith("_") and "tolerance" not in ln.get_label()]
    labels = [ln.get_label() for ln in lines]
    assert len(labels) == len(set(labels))
    # every entry is a curve with points, and every method is named once: in an entry or in the note
    assert all(len(ln.get_xdata()) > 1 for ln in lines)
    named = " ".join(labels) + " " + " ".join(t.get_text() for t in ax.texts)
    for label in r["methods"]:
        assert label in named, label
    looks = [(ln.get_color(), ln.get_linestyle(), ln.get_marker()) for ln in lines]
    assert len(set(looks)) == len(looks), looks
    # methods drawn as separate curves do not coincide (else one would hide the other)
    curves = figure.curves(r)
    firsts = [ln.get_label().split(",")[0] for ln in lines]
    for i, a in enumerate(firsts):
        for b in firsts[i + 1:]:
            assert not figure._same(curves[a], curves[b]), (a, b)


class _ShiftedStart:
    """The trapezoidal rule with its start velocity off by dt/2 times the initial acceleration, as a
    leapfrog form reads v0 as v_{-1/2}: a start inconsistent at first order (the same A and B)."""

    def __init__(self):
        self.m = method("trapezoidal")
        self.samples = self.m.samples

    def difference_form(self, Omega, dt, xi):
        return self.m.difference_form(Omega, dt, xi)

    def integrate(self, omega, dt, n_steps, force, *, u0=0.0, v0=0.0, xi=0.0):
        f0 = force(0.0) if callable(force) else np.asarray(force)[0, 0]
        a0 = f0 - 2 * xi * omega * v0 - omega**2 * u0
        return self.m.integrate(omega, dt, n_steps, force, u0=u0, v0=v0 + 0.5 * dt * a0, xi=xi)


def _startup(m, omega, xi, dt):
    A, _ = m.difference_form(omega * dt, dt, xi)
    lam = np.linalg.eigvals(np.asarray(A, dtype=float))
    idx = response.principal(lam, response.exact_exponents(omega, xi, dt)[:, :1])
    return response.startup_error(m, omega, xi, dt, lam, idx)


def test_the_transient_bound_holds_the_start_up_error():
    """The start-up term of the transient bound: 0 to rounding for the trapezoidal rule (its start is
    its own free vibration), Omega/2 for the start off by dt/2 a0 (the unit force's a0 = 1 against
    the transient amplitude 1/(2 omega**2): |dv0 / (s - s*)| / |c| = dt omega / 2, first order); and
    the shifted start's simulated response to a unit step load is within the bound of a band from 0,
    by more than the drift alone allows (the term is what holds it)."""
    omega, xi = np.array([10.0, 40.0]), np.array([0.02, 0.02])
    for dt in (2.5e-3, 1.25e-3):
        assert np.all(_startup(method("trapezoidal"), omega, xi, dt) <= 1e-9)
        assert _startup(_ShiftedStart(), omega, xi, dt) == pytest.approx(omega * dt / 2, rel=0.02)
    dt, T = 2.5e-3, 2.0
    m = _ShiftedStart()
    n = int(round(T / dt))
    t, u, _ = m.integrate(omega, dt, n, np.ones((n, len(m.samples))), u0=np.zeros(2), v0=np.zeros(2), xi=xi)
    ue = exact.free_response(omega[None, :], np.asarray(t)[:, None], -1.0 / omega[None, :] ** 2, 0.0, xi[None, :])[0]
    simulated = np.max(np.abs(np.asarray(u) - (1.0 / omega**2 + ue)), axis=0) * omega**2
    # a load band from nu = 0 (the step load): the start's error against the free vibration it excites is eps
    bound = response.step_errors(m, omega, xi, dt, (0.0, 0.5), T)
    plain = response.step_errors(method("trapezoidal"), omega, xi, dt, (0.0, 0.5), T)
    assert np.all(simulated <= bound.transient)
    assert np.any(simulated > plain.transient)


def test_a_band_refined_at_the_last_round_still_reports_the_step_above(monkeypatch):
    """The band's refinement clears the errors seen so far; when the checks below the advice then
    pass at once, the step just above it (``hi``) must be evaluated again, not read from the
    cleared table (a KeyError before). An error bound E = (dt / 0.1)**2 * tol meets tol at 0.1."""
    from types import SimpleNamespace

    from postint.advise import search
    from postint.advise.response import StepErrors

    one = np.ones(1)

    class Fake:
        def __init__(self, method, problem):
            self.calls, self.refined = 0, False

        def __call__(self, dt):
            self.calls += 1
            e = 1e-3 * (dt / 0.1) ** 2
            return StepErrors(dt=dt, omega=one, xi=0 * one, rho=one, steady=e * one, steady_nu=one, transient=0 * one,
                              transient_time=one, natural=one, refused=np.zeros(1, bool), unresolved=False)

        def refine_band(self, at):
            first, self.refined = not self.refined, True
            return first  # refines once, at the first round

    monkeypatch.setattr(search, "Evaluator", Fake)
    problem = SimpleNamespace(tol=1e-3, omega=one, load=(0.5, 1.0), band=None, duration=100.0)
    r = search.largest_step(SimpleNamespace(order=2), problem)
    assert r.dt == pytest.approx(0.1, rel=1e-4) and r.beyond.dt > r.dt and r.beyond.error > 1e-3
