"""The exact checks inside the derivation stop a bad scheme (issue 2)."""

import pytest
import sympy as sp

from postint.symbolic.checks import DerivationCheckError, run_checks
from postint.symbolic.methods.interpolants import CubicHermite, LinearLagrange, QuinticHermite
from postint.symbolic.methods.quadrature import gauss_legendre, gauss_lobatto, one_point, simpson
from postint.symbolic.methods.postintegration import INTERPOLATED, SAMPLED, Scheme, derive

half = sp.Rational(1, 2)


def test_registry_schemes_pass():
    from derivations.registry import METHODS

    for scheme in METHODS.values():
        run_checks(derive(scheme))


def test_wrong_declared_parameters_are_caught():
    bad = Scheme("bad", LinearLagrange(), one_point(half, 1), one_point(half, 1), INTERPOLATED,
                 expected={"beta": sp.Rational(1, 6), "gamma": half})
    with pytest.raises(DerivationCheckError, match="beta"):
        run_checks(derive(bad))


def test_inconsistent_weight_is_caught():
    # V_n's rule with weight 2: the acceleration from a constant force is integrated twice over
    bad = Scheme("bad", LinearLagrange(), one_point(half, 1), one_point(half, 2), INTERPOLATED)
    with pytest.raises(DerivationCheckError, match="constant force is not integrated exactly"):
        run_checks(derive(bad))


def test_wrong_stiffness_term_breaks_the_static_fixed_point():
    # an interpolant that drops u_{n+1}: the static solution is no longer a fixed point
    class Broken(LinearLagrange):
        name = "broken"

        def displacement(self, s, n):
            return (1 - s) * n.u0

    bad = Scheme("bad", Broken(), one_point(half, 1), one_point(half, 1), INTERPOLATED)
    with pytest.raises(DerivationCheckError, match="static"):
        run_checks(derive(bad))


def test_other_family_members_derive_and_pass():
    # the family is open: cubic Hermite with 2-point Gauss, quintic Hermite with 4-point Lobatto
    for scheme in (
        Scheme("pi3_gauss2", CubicHermite(), gauss_legendre(2), gauss_legendre(2), SAMPLED),
        Scheme("quintic_lobatto4", QuinticHermite(), gauss_lobatto(4), gauss_lobatto(4), SAMPLED),
        Scheme("pi3_damped_simpson", CubicHermite(), simpson(), simpson(), SAMPLED),
    ):
        d = derive(scheme)
        run_checks(d)
        assert d.B.shape == (2, len(d.samples))


def test_unknown_forcing_mode_is_rejected():
    with pytest.raises(ValueError, match="forcing"):
        Scheme("bad", LinearLagrange(), one_point(half), one_point(half), "sometimes")
