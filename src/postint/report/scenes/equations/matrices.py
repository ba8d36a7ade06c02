"""Eqs. (12)-(14) (Newmark) and (22)-(24) (PI3): the printed A, B and sample fractions against the
derived records, exactly."""

from __future__ import annotations

from postint.report.claims import claim
from postint.report.scenes.equations.common import EXACT, _expr_txt, _is_zero, _matrix, _sp, compare


def _samples_of(rec: dict) -> tuple:
    sp, _, S = _sp()
    return tuple(S.parse(c) for c in rec["samples"])


def _same_samples(got, printed) -> bool:
    return len(got) == len(printed) and all(_is_zero(a - b) for a, b in zip(got, printed))


def _samples_claim(cid, rec, printed, eqname, other, b_check):
    """The printed sample fractions: definitional (the registry takes them as the method's forcing
    rule, so the derivation cannot get them wrong), so the claim counts with the B claim
    ``b_check`` whose columns rest on them, not as a check of its own."""
    got, oth = _samples_of(rec), _samples_of(other)
    same, other_same = _same_samples(got, printed), _same_samples(oth, printed)
    return compare(cid, f"{eqname}: sample fractions r_n = {[str(c) for c in printed]}", same,
                   str([str(c) for c in got]), str([str(c) for c in printed]),
                   "Definitional: the samples are an input of the registry (the method's forcing rule), not derived; "
                   f"what rests on them is {b_check}'s B, whose columns are the loads at these samples, and this "
                   f"claim counts with it.",
                   criterion="the derived sample fractions equal the printed ones exactly, in order",
                   control=f"the {other['method']} record's samples {[str(c) for c in oth]} against the same print: "
                           + ("equal." if other_same else "different."),
                   control_fails=not other_same, check=b_check)


def _matrix_diff(rec, key, printed):
    """(derived matrix, entries that differ from the print); all entries differ when the shapes do."""
    sp, _, S = _sp()
    got = _matrix(rec, key)
    if got.shape != printed.shape:
        return got, [(i, j) for i in range(got.shape[0]) for j in range(got.shape[1])]
    diff = (got - printed).applyfunc(lambda e: sp.simplify(sp.cancel(e)))
    return got, [(i, j) for i in range(diff.shape[0]) for j in range(diff.shape[1]) if diff[i, j] != 0]


def _matrix_claim(cid, rec, key, printed, eqname, other):
    sp, _, S = _sp()
    crit = f"{key} of the derived {rec['method']} record at ξ = 0 equals the printed matrix: " + EXACT
    _, obad = _matrix_diff(other, key, printed)
    ctl = dict(criterion=crit, control=f"the same comparison of the print with the {other['method']} record's "
                                       f"{key}: {len(obad)} entries differ.", control_fails=bool(obad))
    try:
        got, bad = _matrix_diff(rec, key, printed)
    except KeyError:
        return claim(cid, False, f"{eqname}: the derived record has no {key}", **ctl)
    extra = "Entries that differ: " + ", ".join(
        f"[{i + 1},{j + 1}] derived {_expr_txt(sp.factor(got[i, j]))} vs printed {_expr_txt(sp.factor(printed[i, j]))}"
        for i, j in bad) + "." if bad else ""
    return compare(cid, f"{eqname} (undamped)", not bad, "see entries", "see entries", extra, **ctl)


def matrix_claims(rec: dict) -> list:
    """eq12, eq13, eq14, eq22, eq23, eq24 (``rec``: the scene's records by method)."""
    _, paper, _ = _sp()
    claims = []
    claims.append(_matrix_claim("eq12", rec["newmark"], "A", paper.EQ12_A, "eq. (12), Newmark A", rec["pi3"]))
    claims.append(_matrix_claim("eq13", rec["newmark"], "B", paper.EQ13_B, "eq. (13), Newmark B", rec["pi3"]))
    claims.append(_samples_claim("eq14", rec["newmark"], paper.EQ14_SAMPLES, "eq. (14)", rec["pi3"], "eq13"))
    claims.append(_matrix_claim("eq22", rec["pi3"], "A", paper.EQ22_A, "eq. (22), PI3 A", rec["trapezoidal"]))
    claims.append(_matrix_claim("eq23", rec["pi3"], "B", paper.EQ23_B, "eq. (23), PI3 B", rec["trapezoidal"]))
    claims.append(_samples_claim("eq24", rec["pi3"], paper.EQ24_SAMPLES, "eq. (24)", rec["trapezoidal"], "eq23"))
    return claims
