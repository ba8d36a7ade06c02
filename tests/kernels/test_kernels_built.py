"""Kernels of methods built in this test: codegen's three-state and algebraic paths.

- ``cubic_gl2``: cubic Hermite with the 2-point Gauss-Legendre rule for D and V
  (``postintegration.derive``): A rational, B with ``sqrt(3)``, irrational samples
  ``1/2 -+ sqrt(3)/6``, no sample at 0 or 1;
- ``cubic_lob4``: the 4-point Gauss-Lobatto rule: samples ``0, 1/2 -+ sqrt(5)/10, 1``,
  rational and irrational in one block of sample times;
- ``cubic_s38``: Simpson's 3/8 rule: samples ``0, 1/3, 2/3, 1``, on the integer grid q = 3;
- ``newmark3``: Newmark with the states (u, v, a), its two updates plus equilibrium at
  ``t_{n+1}`` solved here with SymPy; its u, v are those of the two-state Newmark
  kernel, its principal roots too, and its third root is 0.

``codegen.method_files`` writes them into a temporary package next to the runtime
(``codegen.package_files``); the package is imported and checked against mpmath,
against the two-state ``newmark`` kernel and for bad input.
"""

from __future__ import annotations

import importlib
import math
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp
from recursion import recursion
from test_kernels_accuracy import check_against_mpmath

from postint import codegen
from postint.codegen import program
from postint.symbolic import symbols as S
from postint.symbolic.analysis import frequency
from postint.symbolic.methods.derived import DerivedMethod, Param
from postint.symbolic.methods.interpolants import CubicHermite
from postint.symbolic.methods.postintegration import Scheme, derive
from postint.symbolic.methods.quadrature import Rule, gauss_legendre, gauss_lobatto

kernels = pytest.importorskip("postint_kernels")

PACKAGE = "built_kernels_under_test"
EPS = np.finfo(float).eps
half = sp.Rational(1, 2)


def newmark3() -> DerivedMethod:
    """Newmark's updates with the acceleration as a state, and equilibrium at t_{n+1}."""
    b, g, dt, xi = S.beta, S.gamma, S.dt, S.xi
    w = S.Omega / dt
    u0, v0, a0, u1, v1, a1, f0, f1 = sp.symbols("u0 v0 a0 u1 v1 a1 f0 f1")
    sol = sp.solve(
        [
            sp.Eq(u1, u0 + dt * v0 + dt**2 * ((half - b) * a0 + b * a1)),
            sp.Eq(v1, v0 + dt * ((1 - g) * a0 + g * a1)),
            sp.Eq(a1 + 2 * xi * w * v1 + w**2 * u1, f1),
        ],
        [u1, v1, a1],
        dict=True,
    )[0]
    y1 = [sp.cancel(sol[q]) for q in (u1, v1, a1)]
    A = sp.Matrix([[sp.factor(sp.diff(e, q)) for q in (u0, v0, a0)] for e in y1])
    B = sp.Matrix([[sp.factor(sp.diff(e, q)) for q in (f0, f1)] for e in y1])
    params = (
        Param(b, sp.Rational(1, 4), 0, half, doc="Newmark's beta"),
        Param(g, half, 0, 1, doc="Newmark's gamma"),
    )
    return DerivedMethod("newmark3", ("u", "v", "a"), params, A, B, (sp.Integer(0), sp.Integer(1)),
                         description="Newmark with the acceleration as a state", producer="test")


def simpson38() -> Rule:
    R = sp.Rational
    return Rule("simpson38", (sp.Integer(0), R(1, 3), R(2, 3), sp.Integer(1)), (R(1, 8), R(3, 8), R(3, 8), R(1, 8)))


@pytest.fixture(scope="module")
def derived():
    return {
        "cubic_gl2": derive(Scheme("cubic_gl2", CubicHermite(), gauss_legendre(2), gauss_legendre(2))),
        "cubic_lob4": derive(Scheme("cubic_lob4", CubicHermite(), gauss_lobatto(4), gauss_lobatto(4))),
        "cubic_s38": derive(Scheme("cubic_s38", CubicHermite(), simpson38(), simpson38())),
        "newmark3": newmark3(),
    }


def _no_closed_form_for_three_states(real):
    """The analysis gives no closed form of eqs. (30)-(31) for three states: the kernel then
    takes eps from the principal root of A (the path under test here)."""

    def args(d):
        return None if d.n_states > 2 else real(d)

    return args


@pytest.fixture(scope="module")
def pkg(derived, tmp_path_factory):
    root = tmp_path_factory.mktemp("kernels")
    folder = root / PACKAGE
    folder.mkdir()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(frequency, "resonance_eps_args", _no_closed_form_for_three_states(frequency.resonance_eps_args))
        files = {}
        for d in derived.values():
            files.update(codegen.method_files(d, {}))
    files.update(codegen.package_files(derived))
    for rel, text in files.items():
        (folder / rel.split("/", 1)[1]).write_text(text)
    sys.path.insert(0, str(root))
    try:
        yield importlib.import_module(PACKAGE)
    finally:
        sys.path.remove(str(root))
        for m in [m for m in sys.modules if m == PACKAGE or m.startswith(PACKAGE + ".")]:
            del sys.modules[m]


def mp_entries(d, which):
    M = d.A if which == "A" else d.B
    args = (S.Omega, S.dt, S.xi, *d.params)
    return [[sp.lambdify(args, M[i, j], modules="mpmath") for j in range(M.shape[1])] for i in range(M.shape[0])]


# ---------------------------------------------------------------- constants and samples


def nearest(c, digits=100):
    with mpmath.workdps(digits):
        return float(mpmath.mpf(sp.N(c, digits)))


def test_constants_are_rounded_once():
    for c in (36 * sp.sqrt(3) + 108, 2 - sp.sqrt(2), sp.sqrt(sp.Rational(3, 7) - sp.Rational(2, 7) * sp.sqrt(sp.Rational(6, 5))),
              sp.Rational(1, 3)):
        hi, lo = program.double_word(c)
        assert hi == nearest(c) == nearest(c, 60)
        with mpmath.workdps(100):
            rest = mpmath.mpf(sp.N(c, 100)) - mpmath.mpf(hi)
            assert lo == float(rest)
            assert abs(rest) <= mpmath.mpf(np.spacing(hi)) / 2  # hi is the nearest double


def test_states_and_samples(pkg, derived):
    for name, d in derived.items():
        k = getattr(pkg, name)
        assert k.STATES == d.states
        assert k.SAMPLES == tuple(nearest(c) for c in d.samples)
    assert pkg.cubic_gl2.SAMPLES == (nearest(half - sp.sqrt(3) / 6), nearest(half + sp.sqrt(3) / 6))
    assert pkg.cubic_s38.SAMPLES == (0.0, 1 / 3, 2 / 3, 1.0)


def test_package_lists_the_built_methods(pkg, derived):
    assert sorted(pkg.METHODS) == sorted(derived)


# ---------------------------------------------------------------- A and B


@pytest.mark.parametrize("which", ["A", "B"])
@pytest.mark.parametrize(
    "name,params",
    [("cubic_gl2", {}), ("cubic_lob4", {}), ("cubic_s38", {}), ("newmark3", {"beta": 0.25, "gamma": 0.5}),
     ("newmark3", {"beta": 0.3025, "gamma": 0.6})],
)
def test_against_mpmath(pkg, derived, name, params, which):
    k = getattr(pkg, name)
    fn = k.amplification if which == "A" else k.load_matrix
    worst = check_against_mpmath(fn, mp_entries(derived[name], which), which, params, f"{name} {params}", seed=2000)
    print(f"{name} {params} {which}: max {worst:.3f} ulp")


def test_shapes(pkg):
    Om = np.linspace(0.0, 3.0, 12).reshape(3, 4)
    assert pkg.newmark3.amplification(Om, 0.1).shape == (3, 4, 3, 3)
    assert pkg.newmark3.load_matrix(Om, 0.1).shape == (3, 4, 3, 2)
    assert pkg.newmark3.amplification(0.5, 0.1).shape == (3, 3)
    assert pkg.cubic_lob4.load_matrix(Om, 0.1).shape == (3, 4, 2, 4)
    A = pkg.newmark3.amplification(Om, 0.1, xi=0.2)
    assert np.array_equal(A[1, 2], pkg.newmark3.amplification(Om[1, 2], 0.1, xi=0.2))


# ---------------------------------------------------------------- integrate


def test_three_state_integrate_is_the_documented_recursion(pkg):
    """a_0 = f(0) - 2 xi omega v0 - omega**2 u0 (the sample at 0), then eq. (10), bit for bit."""
    k = pkg.newmark3
    rng = np.random.default_rng(3)
    n, w, dt, xi, u0, v0 = 200, 2.0, 0.37, 0.1, 0.5, -1.25
    params = {"beta": 0.3025, "gamma": 0.6}
    F = rng.standard_normal((n, 2))
    t, u, v = k.integrate(w, dt, n, F, u0=u0, v0=v0, xi=xi, **params)
    A = k.amplification(w * dt, dt, xi=xi, **params)
    B = k.load_matrix(w * dt, dt, xi=xi, **params)
    a0 = (F[0, 0] - ((2.0 * xi) * w) * v0) - (w * w) * u0
    ur, vr = recursion(A, B, F, (u0, v0, a0))
    assert np.array_equal(u, ur) and np.array_equal(v, vr)
    assert np.array_equal(t, np.arange(n + 1) * dt)


def _close(a, b, n):
    """Two roundings of the same exact recursion: a few eps of the state per step, at most
    linear growth for a stable step."""
    scale = max(np.max(np.abs(b)), 1e-300)
    return np.max(np.abs(a - b)) <= 16 * (n + 1) * EPS * scale


@pytest.mark.parametrize("params", [{}, {"beta": 0.3025, "gamma": 0.6}, {"beta": 1 / 6, "gamma": 0.5}])
def test_three_state_newmark_is_two_state_newmark(pkg, params):
    """Same u and v as the two-state newmark kernel (whose B carries f_n through a_n),
    for one oscillator, modes, samples, callables with and without a modes axis, complex.
    Sample arrays are a load on the time grid (f_{n+1} of a step is f_n of the next): the
    three-state method carries a_{n+1} from f_{n+1}, the two-state one reads f_n again."""
    k3, k2 = pkg.newmark3, kernels.newmark
    rng = np.random.default_rng(5)
    n, dt = 150, 0.05
    omega = np.array([0.0, 0.5, 3.0, 20.0, 40.0])
    xi = np.array([0.0, 0.02, 0.5, 1.0, 3.0])
    u0, v0 = rng.standard_normal(5), rng.standard_normal(5)

    def on_grid(*modes):
        g = rng.standard_normal((n + 1, *modes))
        return np.stack([g[:-1], g[1:]], axis=1)

    cases = [
        (2.0, on_grid(), dict(u0=0.3, v0=-0.2, xi=0.05)),
        (2.0, lambda t: np.sin(1.7 * t) + 0.1, dict(u0=1.0)),
        (omega, on_grid(), dict(u0=u0, v0=v0, xi=xi)),
        (omega, on_grid(5), dict(u0=u0, xi=0.1)),
        (omega, lambda t: np.cos(np.outer(t, [1.0, 0.5, 0.25, 2.0, 3.0])), dict(v0=v0, xi=xi)),
        (omega, lambda t: np.exp(1j * 0.9 * t), dict(u0=u0)),
    ]
    for w, F, kw in cases:
        t3, u3, v3 = k3.integrate(w, dt, n, F, **kw, **params)
        t2, u2, v2 = k2.integrate(w, dt, n, F, **kw, **params)
        assert np.array_equal(t3, t2) and u3.shape == u2.shape and u3.dtype == u2.dtype
        assert _close(u3, u2, n) and _close(v3, v2, n), (w, kw)


def test_rigid_mode_with_a_constant_force_is_exact(pkg):
    """omega = 0: u'' = F, u = F t**2/2, v = F t (dyadic values, so exact in floats)."""
    n, dt, F = 64, 0.125, 3.0
    for name in ("newmark3", "cubic_gl2", "cubic_s38", "cubic_lob4"):
        k = getattr(pkg, name)
        t, u, v = k.integrate(0.0, dt, n, np.full((n, len(k.SAMPLES)), F))
        # Gauss and 3/8 weights are not dyadic: a few ulp of the state per step
        assert np.allclose(u, F * t**2 / 2, rtol=0, atol=8 * n * EPS * F * t[-1] ** 2)
        assert np.allclose(v, F * t, rtol=0, atol=8 * n * EPS * F * t[-1])
    t, u, v = pkg.newmark3.integrate(0.0, dt, n, np.full((n, 2), F))
    assert np.array_equal(u, F * t**2 / 2) and np.array_equal(v, F * t)


class Counting:
    def __init__(self, fn):
        self.fn, self.calls = fn, []

    def __call__(self, t):
        self.calls.append(np.array(t, copy=True))
        return self.fn(t)


@pytest.mark.parametrize("name", ["cubic_gl2", "cubic_lob4", "cubic_s38", "newmark3"])
def test_callable_force_on_the_distinct_sample_times(pkg, derived, name):
    """Rational fractions on the common grid t_n + (p dt)/q, irrational ones at t_n + c dt
    (c correctly rounded); called once, on sorted distinct times; the same as the samples."""
    k = getattr(pkg, name)
    n, w, dt = 40, 3.0, 0.1
    f = Counting(lambda t: np.sin(1.7 * t) + 0.1 * t)
    _, u, v = k.integrate(w, dt, n, f)
    assert len(f.calls) == 1
    times = f.calls[0]
    assert np.all(np.diff(times) > 0)
    samples = derived[name].samples
    q = math.lcm(*(int(c.q) for c in samples if c.is_Rational))
    tn = np.arange(n + 1) * dt

    def at(i, c):
        if c == 0:
            return tn[i]
        if c.is_Rational:
            return tn[i] + (float(c * q) * dt) / float(q)
        return tn[i] + nearest(c) * dt

    want = np.array([[at(i, c) if c != 1 else tn[i + 1] for c in samples] for i in range(n)])
    distinct = sorted(set(want.ravel().tolist()))
    assert times.tolist() == distinct
    one, zero = sp.Integer(1), sp.Integer(0)
    per_step = len(set(samples) - {one}) + (zero not in samples and one in samples)
    assert times.size == per_step * n + (one in samples)
    _, ua, va = k.integrate(w, dt, n, f.fn(want))
    assert np.array_equal(u, ua) and np.array_equal(v, va)


@pytest.mark.parametrize("name", ["cubic_gl2", "cubic_lob4", "newmark3"])
def test_c_and_numpy_fallback_agree_bitwise(pkg, name, monkeypatch):
    k = getattr(pkg, name)
    native = importlib.import_module(f"{PACKAGE}._native")
    if native.library(name) is None:
        pytest.skip("no C accelerator here")
    rng = np.random.default_rng(11)
    S_ = len(k.SAMPLES)
    n, dt = 60, 0.07
    omega = np.array([0.3, 1.0, 10.0])
    Om = np.concatenate([10.0 ** rng.uniform(-5, 5, 50), [0.0, 1.0, np.nextafter(1.0, 2.0), 1e-100, 1e100]])
    cases = [
        (1.3, rng.standard_normal((n, S_)), {"u0": 0.2, "xi": 0.1}),
        (omega, rng.standard_normal((n, S_)), {"xi": np.array([0.0, 0.1, 2.0]), "u0": np.array([1.0, 0.0, -1.0])}),
        (omega, rng.standard_normal((n, S_, 3)), {"v0": 0.5}),
        (omega, lambda t: np.cos(t), {"xi": 0.2}),
        (1.3, lambda t: np.exp(0.5j * t), {"u0": 0.1}),
    ]

    def run():
        return ([k.integrate(w, dt, n, F, **kw) for w, F, kw in cases],
                [k.amplification(Om, 0.5, xi=0.3), k.load_matrix(Om, 0.5, xi=0.3)])

    c = run()
    monkeypatch.setenv("POSTINT_KERNELS_BACKEND", "numpy")
    assert native.library(name) is None
    py = run()
    for a, b in zip(c[0], py[0]):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)
    for x, y in zip(c[1], py[1]):
        assert np.array_equal(x, y) and np.array_equal(np.signbit(x), np.signbit(y))


def test_the_bench_reference_loop_gives_the_same_bits(pkg, tmp_path):
    """The plain C loops of ``make bench`` for three states compute integrate's recursion."""
    from postint.bench import throughput

    native = importlib.import_module(f"{PACKAGE}._native")
    if native._compiler() is None:
        pytest.skip("no C compiler")
    lib = throughput.compile_reference(tmp_path, native.FLAGS)
    for label, n_modes, _, per_mode in throughput.CASES:
        r = throughput.run_case(pkg.newmark3, lib, n_modes, 500, per_mode, 1, {})
        assert r["same_bits"], label


# ---------------------------------------------------------------- frequency functions


def test_transfer_ratio_of_three_states_is_newmarks(pkg):
    """(z I - A) h = B r solved per point gives two-state Newmark's |H_u|/|H_u*| (one scheme)."""
    for params in ({}, {"beta": 0.3025, "gamma": 0.6}):
        for Om in (0.05, 0.5, 2.0, 10.0):
            e = np.concatenate([np.linspace(0.0, 0.95, 20), np.linspace(1.05, 3.0, 20)])
            r3 = pkg.newmark3.transfer_ratio(e, Om, **params)
            r2 = kernels.newmark.transfer_ratio(e, Om, **params)
            # two evaluations of one rational function, each a few roundings: 1e-12 relative,
            # and 1e-14 absolute (the ratio is of order 1) near a zero of H_u, where the
            # numerator cancels
            assert np.allclose(r3, r2, rtol=1e-12, atol=1e-14), (params, Om)
    assert pkg.newmark3.transfer_ratio(1.0, 0.3) == 0.0


def test_resonance_eps_from_the_principal_root(pkg):
    """Three states, no closed form: eps = arg(x)/Omega of A's eigenvalue with positive
    imaginary part; newmark3's principal roots are Newmark's (its third root is 0)."""
    Om = 10.0 ** np.linspace(-3, np.log10(3.0), 60)
    for params in ({}, {"beta": 0.3025, "gamma": 0.6}):
        e3 = pkg.newmark3.resonance_eps(Om, **params)
        e2 = kernels.newmark.resonance_eps(Om, **params)
        # eigvals of the rounded A, balanced: its argument is good to a few eps, so eps to a few
        # eps / Omega (seen: 3.3 eps / Omega; unbalanced, near a Jordan block, 700)
        assert np.all(np.abs(e3 - e2) <= 16 * EPS / Om), (params, np.max(np.abs(e3 - e2) * Om / EPS))
    lam = np.linalg.eigvals(pkg.newmark3.amplification(0.5, 1.0))
    assert np.min(np.abs(lam)) < 1e-15  # the spurious root of the acceleration state


def test_resonance_eps_without_complex_roots_is_an_error(pkg):
    """Central difference (beta = 0) beyond Omega = 2: every root real, no resonance."""
    with pytest.raises(ValueError, match="real"):
        pkg.newmark3.resonance_eps(3.0, beta=0.0, gamma=0.5)
    with pytest.raises(ValueError, match="real"):
        kernels.newmark.resonance_eps(3.0, beta=0.0, gamma=0.5)


def test_closed_form_of_an_irrational_method(pkg, derived):
    """cubic_gl2 (two states) has the analysis' closed form: atan2(b, a)/Omega, the
    argument of its principal root."""
    Om = np.array([0.01, 0.3, 1.0, 2.0])
    eps = pkg.cubic_gl2.resonance_eps(Om)
    A = pkg.cubic_gl2.amplification(Om, 1.0)
    A[:, 0, 1] *= Om  # the state [u, v/omega]: well conditioned eigenvalues
    A[:, 1, 0] /= Om
    arg = np.max(np.angle(np.linalg.eigvals(A)), axis=1)
    # the closed form to about an ulp, the eigenvalues' argument to a few eps
    assert np.all(np.abs(eps - arg / Om) <= 16 * EPS / Om), np.abs(eps - arg / Om) * Om / EPS


def test_codegen_refuses_a_closed_form_that_is_no_root(derived, monkeypatch):
    real = frequency.resonance_eps_args
    monkeypatch.setattr(frequency, "resonance_eps_args", lambda d: (lambda b, a: (-b, a))(*real(d)))
    with pytest.raises(codegen.CodegenError, match="resonance_eps_args"):
        codegen.method_files(derived["cubic_gl2"], {})
    monkeypatch.setattr(frequency, "resonance_eps_args", lambda d: (sp.I * S.Omega, 4 - S.Omega**2))
    with pytest.raises(codegen.CodegenError, match="complex"):
        codegen.method_files(derived["newmark3"], {})


# ---------------------------------------------------------------- bad input


def test_parameters_outside_their_range(pkg):
    k = pkg.newmark3
    F = np.zeros((3, 2))
    calls = {
        "amplification": lambda **p: k.amplification(1.0, 0.1, **p),
        "load_matrix": lambda **p: k.load_matrix(np.array([1.0, 2.0]), 0.1, **p),
        "integrate": lambda **p: k.integrate(1.0, 0.1, 3, F, **p),
        "transfer_ratio": lambda **p: k.transfer_ratio(np.array([0.5]), 1.0, **p),
        "resonance_eps": lambda **p: k.resonance_eps(0.5, **p),
    }
    for fn, call in calls.items():
        for name, value, rng in (("beta", 0.7, "[0, 1/2]"), ("beta", -1e-300, "[0, 1/2]"), ("gamma", 1.5, "[0, 1]"),
                                 ("beta", np.array([0.1, 0.6]), "[0, 1/2]")):
            with pytest.raises(ValueError) as info:
                call(**{name: value})
            assert name in str(info.value) and rng in str(info.value), (fn, str(info.value))
        with pytest.raises(TypeError, match=r"beta: .*None"):
            call(beta=None)
        with pytest.raises(TypeError) as info:
            call(alpha=0.1)
        assert "alpha" in str(info.value) and "beta" in str(info.value) and "gamma" in str(info.value)
    with pytest.raises(TypeError, match="no parameters"):
        pkg.cubic_gl2.integrate(1.0, 0.1, 3, np.zeros((3, 2)), beta=0.3)
    # the ends of a closed range are admitted
    assert np.all(np.isfinite(k.amplification(1.0, 0.1, beta=0.0, gamma=1.0)))
    assert np.all(np.isfinite(k.amplification(1.0, 0.1, beta=0.5, gamma=0.0)))


def test_unstable_three_state_step_names_the_spectral_radius(pkg):
    """Central difference (beta = 0, gamma = 1/2) is unstable for Omega > 2."""
    with pytest.raises(ValueError, match=r"spectral radius of the 3 x 3 A = [0-9.]+ > 1") as info:
        pkg.newmark3.integrate(30.0, 0.1, 5000, np.zeros((5000, 2)), u0=1.0, beta=0.0, gamma=0.5)
    assert "dt" in str(info.value) and "omega" in str(info.value)


@pytest.mark.parametrize("over,exc,word", [
    ({"omega": -1.0}, ValueError, "omega"), ({"dt": 0.0}, ValueError, "dt"), ({"n_steps": 2.5}, TypeError, "n_steps"),
    ({"force": np.zeros((3, 3))}, ValueError, "force"), ({"u0": np.nan}, ValueError, "u0"),
    ({"v0": "x"}, TypeError, "v0"), ({"xi": -0.1}, ValueError, "xi"), ({"force": lambda t: t * np.nan}, ValueError, "force"),
])
@pytest.mark.parametrize("name", ["newmark3", "cubic_gl2"])
def test_integrate_bad_input(pkg, name, over, exc, word):
    k = getattr(pkg, name)
    kw = dict(omega=1.0, dt=0.1, n_steps=3, force=np.zeros((3, len(k.SAMPLES))))
    kw.update(over)
    with pytest.raises(exc) as info:
        k.integrate(kw.pop("omega"), kw.pop("dt"), kw.pop("n_steps"), kw.pop("force"), **kw)
    assert word in str(info.value)


def test_exact_sample_fractions():
    """Fractions of the step as codegen lays them out: rationals on their common grid."""
    from postint.codegen.method import sample_layout

    lit, times, off = sample_layout((sp.Integer(0), sp.Rational(1, 3), sp.Rational(2, 3), sp.Integer(1)))
    assert lit == ("0.0", repr(1 / 3), repr(2 / 3), "1.0")
    assert times == (("0.0", "3.0"), ("1.0", "3.0"), ("2.0", "3.0")) and off == (0, 1, 2, 3)
    c = 2 - sp.sqrt(2)
    lit, times, off = sample_layout((c, sp.Integer(1)))
    assert lit == (repr(nearest(c)), "1.0")
    assert times == (("0.0", "1.0"), (repr(nearest(c)), "0.0")) and off == (1, 2)
