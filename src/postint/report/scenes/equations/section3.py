"""Section 3's identities: the linear interpolant with exact integration is the linear acceleration
method, a single-point rule gives the Newmark family, weight 1 at the midpoint the trapezoidal rule;
each postintegration member derived here against the textbook Newmark step, exactly."""

from __future__ import annotations

from postint.report.claims import claim
from postint.report.scene import Result, Scene
from postint.report.scenes.equations.common import SOURCES, _is_zero, _sp


def _textbook_newmark(beta, gamma):
    """The textbook Newmark step (Hughes 1987, eqs. 9.1.5-9.1.6) in (u, v), force at t_n and t_{n+1}:
    a second route, written as step equations, independent of the postintegration engine."""
    sp, _, S = _sp()
    from postint.symbolic.methods.step_equations import StepMethod, a_n, a_n1, equilibrium, force, u_n, u_n1, v_n, v_n1

    h, half = S.dt, sp.Rational(1, 2)
    step = (
        sp.Eq(u_n1, u_n + h * v_n + h**2 * ((half - beta) * a_n + beta * a_n1)),
        sp.Eq(v_n1, v_n + h * ((1 - gamma) * a_n + gamma * a_n1)),
        equilibrium(a_n, v_n, u_n, force(0)),
        equilibrium(a_n1, v_n1, u_n1, force(1)),
    )
    from postint.symbolic.methods import Param

    params = tuple(Param(x, d, 0, None) for x, d in ((beta, sp.Rational(1, 4)), (gamma, half)) if isinstance(x, sp.Symbol))
    return StepMethod("textbook_newmark", ("u", "v"), (0, 1), step, intermediates=(a_n, a_n1), params=params).derive()


def _same(M, N) -> bool:
    return M.shape == N.shape and all(_is_zero(a - b) for a, b in zip(M, N))


def run_section3(ctx):
    """Section 3: the linear interpolant with exact integration is the linear acceleration method; a
    single-point rule gives the Newmark family; weight 1 at the midpoint gives the trapezoidal rule. Each
    postintegration member is derived here and compared exactly (A and B, undamped and damped) with the
    textbook Newmark step; the control is a member the sentence does not describe."""
    sp, _, S = _sp()
    from postint.symbolic.methods.interpolants import LinearLagrange
    from postint.symbolic.methods.postintegration import INTERPOLATED, SAMPLED, Scheme
    from postint.symbolic.methods.quadrature import exact, one_point

    half = sp.Rational(1, 2)
    b, g = S.beta, S.gamma

    def post(name, rd, rv, forcing=INTERPOLATED, params=()):
        from postint.symbolic.methods import Param

        prm = tuple(Param(p, v, 0, None) for p, v in params)
        return Scheme(name, LinearLagrange(), rule_d=rd, rule_v=rv, forcing=forcing, params=prm).derive()

    ctx.progress(0, 4, "linear acceleration")
    la = post("lin_exact", exact(), exact())
    tb_la = _textbook_newmark(sp.Rational(1, 6), half)
    la_ok = _same(la.A, tb_la.A) and _same(la.B, tb_la.B)
    tb_trap = _textbook_newmark(sp.Rational(1, 4), half)
    la_ctl = _same(la.A, tb_trap.A)
    ctx.progress(1, 4, "one-point rules")
    nm = post("one_point", one_point(2 * b, 1 / (2 * (1 - 2 * b))), one_point(g, 1), params=((b, sp.Rational(1, 4)),
                                                                                          (g, half)))
    tb = _textbook_newmark(b, g)
    nm_ok = _same(nm.A, tb.A) and _same(nm.B, tb.B)
    # control: one point for both integrals at the same place and weight 1 (the sentence's 'related to the
    # position and the weight' is not any placement): c = 1/3 is Newmark with beta = 1/6, gamma = 1/3 ...
    nm_ctl_m = post("one_point_third", one_point(sp.Rational(1, 3), 1), one_point(sp.Rational(1, 3), 1))
    ctx.progress(2, 4, "midpoint")
    mid = post("midpoint", one_point(half, 1), one_point(half, 1))
    mid_A = _same(mid.A, tb_trap.A)
    mid_B = _same(mid.B, tb_trap.B)
    mid_s = post("midpoint_sampled", one_point(half, 1), one_point(half, 1), forcing=SAMPLED)
    mid_sA = _same(mid_s.A, tb_trap.A)
    mid_sB = mid_s.B.shape == tb_trap.B.shape and _same(mid_s.B, tb_trap.B)
    ctl_third = _same(nm_ctl_m.A, tb_trap.A)
    ctx.progress(3, 4, "claims")
    samples = lambda d: "[" + ", ".join(sp.sstr(c) for c in d.samples) + "]"  # noqa: E731
    claims = [
        claim("section3_linear_acceleration", la_ok,
              "Section 3: integrating eqs. (20)-(21) exactly with the linear interpolant gives the linear acceleration "
              "method. The postintegration member (linear Lagrange displacement interpolant, exact integration, force "
              "linear over the step) derived here against the textbook Newmark step with β = 1/6, γ = 1/2 (Hughes "
              f"1987, written as step equations and row-reduced): A {'equal' if _same(la.A, tb_la.A) else 'DIFFERENT'}, "
              f"B {'equal' if _same(la.B, tb_la.B) else 'DIFFERENT'}, exactly, with damping (symbolic ξ).",
              {"A_equal": _same(la.A, tb_la.A), "B_equal": _same(la.B, tb_la.B)},
              criterion="A and B of the member equal the textbook step's exactly (SymPy, every entry, ξ symbolic)",
              control=f"the same member against the textbook trapezoidal rule (β = 1/4): A {'equal' if la_ctl else 'different'}.",
              control_fails=not la_ctl),
        claim("section3_one_point_newmark", nm_ok,
              "Section 3: a single-point quadrature rule gives the Newmark methods, β and γ related to the position and "
              "weight of the point. The member with the displacement integral's point at s = 2β, weight 1/(2(1 - 2β)) "
              "(exact for a constant acceleration) and the velocity integral's at s = γ, weight 1, derived with β, γ "
              f"symbolic, against the textbook Newmark step in β, γ: A {'equal' if _same(nm.A, tb.A) else 'DIFFERENT'}, "
              f"B {'equal' if _same(nm.B, tb.B) else 'DIFFERENT'}, exactly, for every β, γ.",
              {"A_equal": _same(nm.A, tb.A), "B_equal": _same(nm.B, tb.B)},
              criterion="A and B equal the textbook Newmark step's as functions of β, γ and ξ (SymPy)",
              control="one point at s = 1/3 with weight 1 for both integrals (a placement the relation does not give "
                      f"for the trapezoidal rule) against the textbook trapezoidal step: A {'equal' if ctl_third else 'different'}.",
              control_fails=not ctl_third),
        claim("section3_midpoint_trapezoidal", mid_A and mid_B and not mid_sB,
              "Section 3: the trapezoidal rule is obtained setting the weight equal to 1 and placing the integration "
              "point in the middle. Against the textbook trapezoidal rule (β = 1/4, γ = 1/2): with the force linear over "
              f"the step (samples {samples(mid)}), A {'equal' if mid_A else 'DIFFERENT'} and B "
              f"{'equal' if mid_B else 'DIFFERENT'}; with the force sampled where the rule samples it (the midpoint, "
              f"samples {samples(mid_s)}), A {'equal' if mid_sA else 'DIFFERENT'} but B "
              f"{'equal' if mid_sB else 'different'}: the identity holds for the amplification matrix alone, and for B "
              "only under the assumption the sentence leaves unsaid, f(t_n + Δt/2) = (f_n + f_{n+1})/2 (the force "
              "linear over the step).",
              {"A_equal": mid_A, "B_equal_interpolated": mid_B, "A_equal_sampled": mid_sA, "B_equal_sampled": mid_sB},
              reading="'the trapezoidal rule is obtained' as the whole step, A and B, which needs the forcing linear "
                      "over the step; sampled at the midpoint the rule gives the trapezoidal A with another B",
              criterion="A and B equal the textbook trapezoidal step's exactly with interpolated forcing, and B differs "
                        "with sampled forcing (the assumption is needed)",
              control="one point at s = 1/3, weight 1: A " + ("equal" if ctl_third else "different")
                      + " from the trapezoidal rule's.",
              control_fails=not ctl_third),
    ]
    ctx.progress(4, 4, "done")
    return Result(data={}, claims=claims)


SCENES = [
    Scene("section3", "Section 3: the Newmark members as postintegration methods", (), {}, (), run_section3,
          order=3, needs_sympy=True,
          sources=SOURCES + ("postint.symbolic.methods.postintegration", "postint.symbolic.methods.step_equations",
                             "postint.symbolic.methods.quadrature", "postint.symbolic.methods.interpolants")),
]
