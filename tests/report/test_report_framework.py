"""The scene framework: skip-if-unchanged, declared outputs, failures keep
old results, deterministic PNG bytes, atomic stored results."""

from __future__ import annotations

import importlib.util
import json
import pkgutil

import numpy as np
import pytest

from postint.report import runner, store
from postint.report.claims import claim
from postint.report.document import all_text
from postint.report.scene import Result, Scene, inputs_hash
from postint.report.scenes import all_scenes

CALLS: list[str] = []


def _run_ok(ctx):
    CALLS.append(ctx.scene.name)
    from postint.presentation import plots

    fig, ax = plots.figure()
    x = np.linspace(0.0, 1.0, 50)
    ax.plot(x, x ** ctx.params["p"], label="x^p")
    ax.set_xlabel("x (-)")
    ax.legend()
    data = {"value": np.float64(ctx.params["p"]) * 2}
    if ctx.wants("series"):
        data["series"] = x[:3]
    return Result(
        data=data,
        figures={f"{ctx.scene.name}_plot": fig},
        tables={"A table": "| a |\n|---|\n| 1 |\n"},
        claims=[claim(f"{ctx.scene.name}_claim", True, "measured 1.0", {"x": 1.0}, criterion="x >= 1",
                      control="a case with x = 0: 0 < 1.", control_fails=True)],
        files={f"{ctx.scene.name}.csv": "a,b\n1,2\n"},
    )


def _run_bad_output(ctx):
    return Result(data={"undeclared": 1.0})


def _run_raises(ctx):
    raise ZeroDivisionError("boom")


def scene(name="demo", p=2.0, run=_run_ok, outputs=("value",)):
    return Scene(name=name, title=f"Demo {name}", methods=(), params={"p": p}, outputs=outputs, run=run)


def _go(tmp_path, scenes, **kw):
    return runner.run(None, scenes=scenes, out_dir=tmp_path / "report", derived_dir=tmp_path / "derived", **kw)


def test_unchanged_scene_is_not_recomputed(tmp_path):
    CALLS.clear()
    assert _go(tmp_path, [scene()]) == 0
    assert CALLS == ["demo"]
    assert _go(tmp_path, [scene()]) == 0
    assert CALLS == ["demo"], "an unchanged scene ran again"
    # a changed parameter is a changed input
    assert _go(tmp_path, [scene(p=3.0)]) == 0
    assert CALLS == ["demo", "demo"]
    # --force re-runs
    assert _go(tmp_path, [scene(p=3.0)], force=True) == 0
    assert CALLS == ["demo", "demo", "demo"]
    # a deleted figure makes the stored result incomplete: re-run
    (tmp_path / "report" / "demo_plot.png").unlink()
    assert _go(tmp_path, [scene(p=3.0)]) == 0
    assert CALLS == ["demo"] * 4


def test_hash_covers_declared_inputs(tmp_path):
    base = inputs_hash(scene(), tmp_path)
    assert inputs_hash(scene(), tmp_path) == base
    assert inputs_hash(scene(p=2.5), tmp_path) != base
    assert inputs_hash(scene(outputs=("value", "series")), tmp_path) != base
    # a derived record of a declared method is an input
    s = Scene("m", "m", ("fake_method",), {}, (), _run_ok)
    h0 = inputs_hash(s, tmp_path)
    (tmp_path / "fake_method.json").write_text("{}")
    assert inputs_hash(s, tmp_path) != h0


def test_outputs_are_declared_and_stored(tmp_path):
    assert _go(tmp_path, [scene(outputs=("value", "series"))]) == 0
    st = json.loads((tmp_path / "report" / ".scenes" / "demo.json").read_text())
    assert st["data"] == {"value": 4.0, "series": [0.0, 1 / 49, 2 / 49]}
    assert st["figures"] == ["demo_plot"] and st["files"] == ["demo.csv"]
    claims = json.loads((tmp_path / "report" / "claims.json").read_text())
    assert claims == [{"id": "demo_claim", "status": "reproduced", "detail": "measured 1.0", "criterion": "x >= 1",
                       "control": "a case with x = 0: 0 < 1. The criterion fails there, as it should.",
                       "check": "demo_claim", "measured": {"x": 1.0}}]
    md = all_text(tmp_path / "report")
    assert "![demo_plot](demo_plot.png)" in md and "demo_claim" in md


def test_undeclared_output_fails_and_failure_keeps_previous_result(tmp_path):
    assert _go(tmp_path, [scene()]) == 0
    before = (tmp_path / "report" / ".scenes" / "demo.json").read_bytes()
    png = (tmp_path / "report" / "demo_plot.png").read_bytes()
    # same name, failing run: non-zero exit, old result and files intact, other scenes still run
    CALLS.clear()
    rc = _go(tmp_path, [scene(p=5.0, run=_run_raises), scene("other")])
    assert rc == 1
    assert CALLS == ["other"]
    assert (tmp_path / "report" / ".scenes" / "demo.json").read_bytes() == before
    assert (tmp_path / "report" / "demo_plot.png").read_bytes() == png
    md = all_text(tmp_path / "report")
    assert "ZeroDivisionError" in md
    assert _go(tmp_path, [scene("bad", run=_run_bad_output)]) == 1
    assert store.load(tmp_path / "report", "bad") is None


def test_png_bytes_are_deterministic(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    assert runner.run(None, scenes=[scene()], out_dir=a, derived_dir=tmp_path) == 0
    assert runner.run(None, scenes=[scene()], out_dir=b, derived_dir=tmp_path) == 0
    pa, pb = (a / "demo_plot.png").read_bytes(), (b / "demo_plot.png").read_bytes()
    assert pa == pb
    assert pa[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"Software" not in pa and b"matplotlib" not in pa.lower()
    for name in ("REPORT.md", "claims.json"):
        assert (a / name).read_bytes() == (b / name).read_bytes()


def test_unknown_scene_name(tmp_path, capsys):
    rc = runner.run(["nope"], scenes=[scene()], out_dir=tmp_path / "r", derived_dir=tmp_path)
    assert rc == 2
    assert "unknown SCENE=nope" in capsys.readouterr().err


def test_nan_is_refused():
    with pytest.raises(ValueError, match="not finite"):
        store.jsonable({"x": [1.0, float("nan")]})



def test_a_package_among_a_scenes_sources_comes_with_its_modules():
    """``inputs_hash`` reads a package's ``__init__.py`` only: a scene that depends on a package
    names each of its modules too, else an edit of one of them leaves the scene "unchanged"."""
    missing = set()
    seen_package = False
    for sc in all_scenes():
        names = {sc.module, *sc.sources}
        for name in sorted(names):
            spec = importlib.util.find_spec(name)
            if spec is None or not spec.submodule_search_locations:
                continue
            seen_package = True
            modules = {f"{name}.{m.name}" for m in pkgutil.iter_modules(spec.submodule_search_locations)}
            if not modules <= names:
                missing.add((sc.name, name))
    assert seen_package, "no scene lists a package: the check has nothing to check"
    assert not missing, f"scenes whose sources name a package but not all of its modules: {sorted(missing)}"
