"""The dissipative scenes' stable-set check: the derived ends are boundaries, HHT's published end is not."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest
from repo_paths import DERIVED

from postint.report.scenes import dissipative as D


def _scene(name):
    (s,) = [s for s in D.SCENES if s.name == name]
    return s


def test_ends_come_from_the_records():
    hht = json.loads((DERIVED / "hht.json").read_text())["stability_conditions"]
    ends = D.stable_set_ends(hht)
    assert sorted(e for _, e, _ in ends) == [-0.5, 0.0]
    assert {side for _, _, side in ends} == {-1, 1}
    with pytest.raises(ValueError, match="simple comparison"):
        D.stable_set_ends(["(alpha >= 0) | (alpha <= -1)"])


def test_members_as_generalized_alpha():
    # HHT's alpha_f = -alpha, WBZ's alpha_m = alpha; both with beta = (1 - alpha)**2/4, gamma = 1/2 - alpha
    assert D.as_generalized_alpha("hht", -0.25) == {"alpha_m": 0.0, "alpha_f": 0.25, "beta": 1.5625 / 4, "gamma": 0.75}
    assert D.as_generalized_alpha("wbz", -0.25) == {"alpha_m": -0.25, "alpha_f": 0.0, "beta": 1.5625 / 4, "gamma": 0.75}


def test_stable_set_claim_and_its_control(run_scene):
    scene = _scene("dissipative_stability")
    scene = replace(scene, params={**scene.params, "n": 141})  # a coarser Omega grid: instability shows by Omega ~ 10
    res = run_scene(scene)
    (c,) = res.claims
    assert c["id"] == "family_stable_sets"
    ends = res.data["ends"]
    control = ends.pop("control (HHT 1977)")
    assert all(v["ok"] for v in ends.values()), ends
    # the control: beyond HHT's -1/3 the members are still stable, so -1/3 is not a boundary
    assert control["max_rho_outside"] <= 1 + scene.params["inside_tol"]
    # the verdict, recomputed here without the scene's numbers: numpy's eigenvalues of the kernels'
    # A (hht and wbz as generalized-alpha members, rho_inf through its own kernel) on a log grid,
    # just inside and just outside each end the records give; the status must be what that gives
    assert c["status"] == ("reproduced" if _ends_are_boundaries() else "not-reproduced")
    # every finite end where the step is defined outside shows growth there
    assert sum(v["max_rho_outside"] is not None and v["max_rho_outside"] > 1.01 for v in ends.values()) >= 4


def _max_rho(family, value, Om):
    import numpy as np

    import postint_kernels as K

    if family == "rho_inf" and 0 <= value <= 1:
        A = K.generalized_alpha.amplification(Om, 1.0, rho_inf=value)  # its own kernel, exact in rho_inf
    elif family == "rho_inf":  # outside the kernel's range [0, 1]: Chung & Hulbert's map, in floats
        am, af = (2 * value - 1) / (value + 1), value / (value + 1)
        A = K.generalized_alpha.amplification(Om, 1.0, alpha_m=am, alpha_f=af, beta=(1 - am + af) ** 2 / 4,
                                              gamma=0.5 - am + af)
    else:  # HHT: alpha_f = -alpha; WBZ: alpha_m = alpha; beta = (1 - alpha)**2/4, gamma = 1/2 - alpha
        am, af = (0.0, -value) if family == "hht" else (value, 0.0)
        A = K.generalized_alpha.amplification(Om, 1.0, alpha_m=am, alpha_f=af, beta=(1 - value) ** 2 / 4,
                                              gamma=0.5 - value)
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def _ends_are_boundaries(step=0.01) -> bool:
    """Every finite end of the records' stable sets: stable 0.01 inside (rho <= 1 + 1e-9), unstable 0.01
    outside (rho > 1 + 1e-4) where the kernel admits the member."""
    import numpy as np

    Om = np.geomspace(1e-3, 1e4, 141)
    sets = {
        "hht": json.loads((DERIVED / "hht.json").read_text())["stability_conditions"],
        "wbz": json.loads((DERIVED / "wbz.json").read_text())["stability_conditions"],
        "rho_inf": json.loads((DERIVED / "generalized_alpha.json").read_text())["reparametrised_stability"]["rho_inf"][
            "stability_conditions"],
    }
    for fam, conds in sets.items():
        for c in conds:
            op, num = c.split()[1], c.split()[2]
            end = float(eval(num))  # noqa: S307 (a record's rational, e.g. -1/2)
            side = 1 if op.startswith(">") else -1
            if _max_rho(fam, end + side * step, Om) > 1 + 1e-9:
                return False
            try:
                out = _max_rho(fam, end - side * step, Om)
            except ValueError:
                continue  # beyond the parameter's range: the step is not defined there
            if out <= 1 + 1e-4:
                return False
    return True
