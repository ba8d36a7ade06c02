"""Bad input to the kernels (docs/interface.md): every public function of every
registered method's module raises ValueError or TypeError whose message names
the parameter, and no result silently carries NaN or inf that the input did not."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import registry_cases

pytest.importorskip("postint_kernels")

METHODS = registry_cases.names()
#: (method, parameter) for every parameter of every registered method
PARAMETERS = [(m, p) for m in METHODS for p in registry_cases.defaults(m)]
#: every parameter name some registered method takes
ALL_PARAMETERS = sorted({p for _, p in PARAMETERS})
NAN, INF = float("nan"), float("inf")


def kern(m):
    return importlib.import_module(f"postint_kernels.{m}")


def _force(k, n=3):
    return np.zeros((n, len(k.SAMPLES)))


INTEGRATE_BAD = [
    # (kwargs over the good call, exception, word in the message)
    ({"omega": -1.0}, ValueError, "omega"),
    ({"omega": NAN}, ValueError, "omega"),
    ({"omega": INF}, ValueError, "omega"),
    ({"omega": "fast"}, TypeError, "omega"),
    ({"omega": 1j}, TypeError, "omega"),
    ({"omega": np.ones((2, 2))}, ValueError, "omega"),
    ({"dt": 0.0}, ValueError, "dt"),
    ({"dt": -0.1}, ValueError, "dt"),
    ({"dt": NAN}, ValueError, "dt"),
    ({"dt": INF}, ValueError, "dt"),
    ({"dt": [0.1, 0.2]}, ValueError, "dt"),
    ({"dt": None}, (TypeError, ValueError), "dt"),
    ({"n_steps": -1}, ValueError, "n_steps"),
    ({"n_steps": 2.5}, TypeError, "n_steps"),
    ({"n_steps": True}, TypeError, "n_steps"),
    ({"n_steps": "3"}, TypeError, "n_steps"),
    ({"force": None}, TypeError, "force"),
    ({"force": "sin"}, TypeError, "force"),
    ({"force": np.zeros((4, 1))}, ValueError, "force"),
    ({"force": lambda t: np.zeros(3)}, ValueError, "force"),
    ({"force": lambda t: t * np.nan}, ValueError, "force"),
    ({"u0": NAN}, ValueError, "u0"),
    ({"u0": [1.0, 2.0]}, ValueError, "u0"),
    ({"v0": INF}, ValueError, "v0"),
    ({"v0": "x"}, TypeError, "v0"),
    ({"xi": -0.1}, ValueError, "xi"),
    ({"xi": NAN}, ValueError, "xi"),
]


@pytest.mark.parametrize("m", METHODS)
@pytest.mark.parametrize("over,exc,word", INTEGRATE_BAD)
def test_integrate_bad_input(m, over, exc, word):
    k = kern(m)
    kw = dict(omega=1.0, dt=0.1, n_steps=3, force=_force(k))
    kw.update(over)
    with pytest.raises(exc) as info:
        k.integrate(kw.pop("omega"), kw.pop("dt"), kw.pop("n_steps"), kw.pop("force"), **kw)
    assert word in str(info.value)


@pytest.mark.parametrize("m", METHODS)
def test_integrate_bad_per_mode_shapes(m):
    k = kern(m)
    w = np.array([1.0, 2.0, 3.0])
    for name in ("u0", "v0", "xi"):
        with pytest.raises(ValueError) as info:
            k.integrate(w, 0.1, 3, _force(k), **{name: [0.0, 0.0]})
        assert name in str(info.value)
    with pytest.raises(ValueError, match="force"):
        k.integrate(w, 0.1, 3, np.zeros((3, len(k.SAMPLES), 2)))


@pytest.mark.parametrize("fn", ["amplification", "load_matrix"])
@pytest.mark.parametrize("m", METHODS)
@pytest.mark.parametrize(
    "args,kw,exc,word",
    [
        ((-1.0, 0.1), {}, ValueError, "Omega"),
        ((NAN, 0.1), {}, ValueError, "Omega"),
        (("a", 0.1), {}, TypeError, "Omega"),
        ((1.0, 0.0), {}, ValueError, "dt"),
        ((1.0, -INF), {}, ValueError, "dt"),
        ((1.0, 0.1), {"xi": -1.0}, ValueError, "xi"),
        ((np.ones(3), np.ones(2)), {}, ValueError, "Omega"),
    ],
)
def test_matrices_bad_input(fn, m, args, kw, exc, word):
    with pytest.raises(exc) as info:
        getattr(kern(m), fn)(*args, **kw)
    assert word in str(info.value)


@pytest.mark.parametrize("fn", ["amplification", "load_matrix", "integrate", "transfer_ratio"])
@pytest.mark.parametrize("value", [NAN, INF, "x"])
@pytest.mark.parametrize("m,name", PARAMETERS, ids=[f"{m}-{p}" for m, p in PARAMETERS])
def test_bad_parameter_values(fn, m, name, value):
    k = kern(m)
    args = {"amplification": (1.0, 0.1), "load_matrix": (1.0, 0.1), "integrate": (1.0, 0.1, 3, _force(k)),
            "transfer_ratio": (np.array([0.5]), 1.0)}[fn]
    with pytest.raises((ValueError, TypeError)) as info:
        getattr(k, fn)(*args, **{name: value})
    assert name in str(info.value)


@pytest.mark.parametrize("m", METHODS)
def test_parameters_of_other_methods_are_refused(m):
    """A keyword that is not one of this method's parameters is a TypeError naming it."""
    k = kern(m)
    for name in [p for p in ALL_PARAMETERS if p not in registry_cases.defaults(m)] + ["not_a_parameter"]:
        with pytest.raises(TypeError, match=name):
            k.integrate(1.0, 0.1, 3, _force(k), **{name: 0.3})


@pytest.mark.parametrize("m", METHODS)
def test_transfer_ratio_bad_input(m):
    k = kern(m)
    with pytest.raises(ValueError, match="eps"):
        k.transfer_ratio(np.array([NAN]), 1.0)
    with pytest.raises(ValueError, match="Omega"):
        k.transfer_ratio(np.array([0.5]), 0.0)
    with pytest.raises(TypeError, match="eps"):
        k.transfer_ratio("half", 1.0)


@pytest.mark.parametrize("m", METHODS)
def test_overflow_is_an_error_not_inf(m):
    """A force too large for float64 (the exact answer overflows too) is refused, not returned as inf."""
    k = kern(m)
    with pytest.raises(ValueError, match="overflow"):
        # u ~ f t**2/2 = 1e308 * 1250 at t = 50: the exact solution overflows as well
        k.integrate(1e-3, 1.0, 50, np.full((50, len(k.SAMPLES)), 1e308))
