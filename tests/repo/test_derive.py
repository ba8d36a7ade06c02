"""``make derive``: determinism, single-method runs, skipping, and failures that leave the rest intact."""

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from repo_paths import ROOT


def run_derive(*args, seed="0", cwd=ROOT):
    env = dict(os.environ, PYTHONHASHSEED=seed)
    return subprocess.run(
        [sys.executable, "-m", "derivations.derive", *args],
        cwd=cwd, env=env, capture_output=True, text=True, timeout=600,
    )


def tree(folder: Path) -> dict:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def import_package(out: Path) -> subprocess.CompletedProcess:
    """Import the kernel package written to ``out`` in a fresh interpreter, use every module,
    and print its METHODS as JSON."""
    code = (
        "import json, postint_kernels as k\n"
        "for m in k.METHODS:\n"
        "    getattr(k, m).amplification(0.1, 0.01)\n"
        "print(json.dumps(list(k.METHODS)))\n"
    )
    env = dict(os.environ, PYTHONPATH=str(out), POSTINT_KERNELS_BACKEND="numpy")
    return subprocess.run([sys.executable, "-c", code], cwd=out, env=env, capture_output=True, text=True, timeout=120)


def first_method():
    """The first registered method: the runs below derive one real method beside the failing one."""
    from derivations.registry import METHODS

    return next(iter(METHODS))


def test_one_method_alone_is_byte_identical_under_different_hash_seeds(tmp_path):
    # the full-registry comparison with the committed tree is test_generated_fresh.py
    from derivations.registry import METHODS

    name = first_method()
    a, b = tmp_path / "a", tmp_path / "b"
    for out, seed in ((a, "1"), (b, "4242")):
        r = run_derive("--force", "--method", name, "--out", str(out), seed=seed)
        assert r.returncode == 0, r.stderr
    ta, tb = tree(a), tree(b)
    assert ta.keys() == tb.keys()
    differing = [k for k in ta if ta[k] != tb[k]]
    assert not differing, f"output depends on PYTHONHASHSEED: {differing}"
    assert f"derived/{name}.json" in ta
    assert not [m for m in METHODS if m != name and f"derived/{m}.json" in ta]
    # the package of a single-method run imports that method only
    r = import_package(a)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == [name]


def test_unchanged_method_is_skipped(tmp_path):
    name = first_method()
    r = run_derive("--method", name, "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert f"{name}: deriving" in r.stdout and "1 derived, 0 unchanged, 0 failed" in r.stdout
    r = run_derive("--method", name, "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert f"{name}: unchanged, skipped" in r.stdout and "0 derived, 1 unchanged, 0 failed" in r.stdout
    # a deleted output makes it re-derive even without FORCE
    (tmp_path / "derived" / f"{name}.json").unlink()
    r = run_derive("--method", name, "--out", str(tmp_path))
    assert f"{name}: deriving" in r.stdout and (tmp_path / "derived" / f"{name}.json").exists()


def test_unknown_method_is_a_clear_error(tmp_path):
    from derivations.registry import METHODS

    r = run_derive("--method", "no_such_method", "--out", str(tmp_path))
    assert r.returncode == 2
    assert "unknown METHOD='no_such_method'" in r.stderr and all(m in r.stderr for m in METHODS)
    assert not any(tmp_path.iterdir())


# ---------------------------------------------------------------- failing methods


class Unbuildable:
    """A registry definition whose derivation raises (the derive stage fails)."""

    name = "bad"
    params = ()

    def fingerprint(self) -> str:
        return "unbuildable"

    def derive(self):
        raise ZeroDivisionError("the interpolant has no nodes")


def _good_copy(name="bad"):
    """A copy of the first registered method under another name (a real derivation)."""
    from derivations.registry import METHODS

    return dataclasses.replace(METHODS[first_method()], name=name)


def _failing(stage, monkeypatch):
    """A definition named ``bad`` that fails in ``stage`` (the other methods are unaffected)."""
    import sympy as sp

    from postint import pipeline

    if stage == "derive":
        return Unbuildable()
    if stage == "checks":
        # a value the derivation does not give: the exact check refuses it
        return dataclasses.replace(_good_copy(), expected={"beta": sp.Rational(1, 7)})
    module = {"analysis": pipeline.analysis, "codegen": pipeline.codegen}[stage]
    attr = {"analysis": "analyse", "codegen": "method_files"}[stage]
    real = getattr(module, attr)

    def fails_for_bad(d, *args, **kwargs):
        if d.name == "bad":
            raise ValueError(f"no {stage} for this method")
        return real(d, *args, **kwargs)

    monkeypatch.setattr(module, attr, fails_for_bad)
    return _good_copy()


STAGE_REASON = {
    "derive": "ZeroDivisionError: the interpolant has no nodes",
    "checks": "DerivationCheckError: ",
    "analysis": "ValueError: no analysis for this method",
    "codegen": "ValueError: no codegen for this method",
}


@pytest.mark.parametrize("stage", ["derive", "checks", "analysis", "codegen"])
def test_failed_method_writes_nothing_and_the_run_goes_on(stage, tmp_path, monkeypatch, capsys):
    from derivations import derive, registry

    good = first_method()
    monkeypatch.setattr(registry, "METHODS", {"bad": _failing(stage, monkeypatch), good: registry.METHODS[good]})
    assert derive.main(["--out", str(tmp_path)]) == 1
    out, err = capsys.readouterr()
    assert f"bad failed in {stage} ({STAGE_REASON[stage]}" in err and "nothing of it was written" in err
    assert "1 derived, 0 unchanged, 1 failed" in err
    assert "Traceback" not in err  # only with --verbose
    written = tree(tmp_path)
    assert not [f for f in written if "bad" in f], sorted(written)
    assert f"derived/{good}.json" in written and f"postint_kernels/{good}.py" in written
    manifest = json.loads(written["MANIFEST.json"])
    assert sorted(manifest["methods"]) == [good]
    r = import_package(tmp_path)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == [good]


def test_failure_then_single_method_run_keeps_the_package_importable(tmp_path, monkeypatch, capsys):
    """A failed method, then ``make derive METHOD=<another>``: the package imports only what exists."""
    from derivations import derive, registry

    good = first_method()
    monkeypatch.setitem(registry.METHODS, "bad", Unbuildable())
    assert derive.main(["--method", "bad", "--out", str(tmp_path)]) == 1
    assert "bad failed in derive" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # nothing at all: there was no package to update
    assert derive.main(["--method", good, "--out", str(tmp_path)]) == 0
    init = (tmp_path / "postint_kernels" / "__init__.py").read_text()
    assert "import bad" not in init
    r = import_package(tmp_path)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == [good]
    # and the failure again, now that the package exists: it still lists the good method only
    assert derive.main(["--method", "bad", "--out", str(tmp_path)]) == 1
    assert json.loads(import_package(tmp_path).stdout) == [good]


def test_failure_of_a_derived_method_keeps_its_previous_files(tmp_path, monkeypatch, capsys):
    from derivations import derive, registry
    from postint import pipeline

    good = first_method()
    monkeypatch.setattr(registry, "METHODS", {good: registry.METHODS[good]})
    assert derive.main(["--out", str(tmp_path)]) == 0
    before = tree(tmp_path)

    def broken(d, record):
        raise RuntimeError("emitter broken")

    monkeypatch.setattr(pipeline.codegen, "method_files", broken)
    assert derive.main(["--force", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert f"{good} failed in codegen (RuntimeError: emitter broken); nothing of it was written; its previous files stay" in err
    assert tree(tmp_path) == before
    assert json.loads(import_package(tmp_path).stdout) == [good]


def test_verbose_prints_the_traceback(tmp_path, monkeypatch, capsys):
    from derivations import derive, registry

    monkeypatch.setattr(registry, "METHODS", {"bad": Unbuildable()})
    assert derive.main(["--verbose", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "Traceback" in err and "ZeroDivisionError: the interpolant has no nodes" in err and "test_derive.py" in err


@pytest.mark.parametrize("key", ["not-a-module", "_private", "class"])
def test_registry_key_that_is_no_module_name_is_refused(key, tmp_path, monkeypatch, capsys):
    from derivations import derive, registry

    good = first_method()
    monkeypatch.setattr(registry, "METHODS", {key: registry.METHODS[good]})
    assert derive.main(["--out", str(tmp_path)]) == 1
    assert f"{key} failed in registry (ValueError: " in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_registry_key_must_match_the_definition_name(tmp_path, monkeypatch, capsys):
    from derivations import derive, registry

    monkeypatch.setattr(registry, "METHODS", {"other": _good_copy("renamed")})
    assert derive.main(["--out", str(tmp_path)]) == 1
    assert "registry key 'other' holds a definition named 'renamed'" in capsys.readouterr().err


# ---------------------------------------------------------------- per-method fingerprints


def test_a_method_is_keyed_by_its_own_definition_not_by_the_registry_file():
    from derivations import derive
    from derivations.registry import METHODS

    sources = derive._source_files()
    assert ROOT / "derivations" / "registry.py" not in sources
    # nor the modules of definitions it lists: moving a definition between them re-keys nothing
    from derivations import registry

    for module, _ in registry.LISTED:
        assert Path(module.__file__).resolve() not in sources, module.__name__
    assert ROOT / "derivations" / "derive.py" in sources
    assert any(p.is_relative_to(ROOT / "src" / "postint" / "symbolic") for p in sources)
    keys = {name: derive.inputs_hash(d) for name, d in METHODS.items()}
    assert len(set(keys.values())) == len(keys)
    assert keys == {name: derive.inputs_hash(d) for name, d in METHODS.items()}  # deterministic
    # every text field of every definition is an input (what the kernels' docstrings print, too)
    for name, d in METHODS.items():
        for f in dataclasses.fields(d):
            value = getattr(d, f.name)
            if isinstance(value, str) and f.name not in ("name", "forcing"):  # forcing: one of two words
                edited = dataclasses.replace(d, **{f.name: value + " (edited)"})
                assert derive.inputs_hash(edited) != keys[name], f"{name}: editing {f.name} keeps its key"


def test_the_registry_lists_exactly_the_definitions(monkeypatch):
    """A definition its module holds but the registry does not list (or the reverse) fails the
    import, naming it."""
    from derivations import registry

    module, names = registry.LISTED[0]
    monkeypatch.setitem(module.DEFINITIONS, "unlisted_member", module.DEFINITIONS[names[0]])
    with pytest.raises(ImportError, match="unlisted_member"):
        registry._methods()
    monkeypatch.delitem(module.DEFINITIONS, "unlisted_member")
    monkeypatch.delitem(module.DEFINITIONS, names[0])
    with pytest.raises(ImportError, match=names[0]):
        registry._methods()


def test_a_method_taken_out_of_the_registry_loses_its_files(tmp_path, monkeypatch, capsys):
    from derivations import derive, registry

    one, two = _good_copy("one"), _good_copy("two")
    monkeypatch.setattr(registry, "METHODS", {"one": one, "two": two})
    assert derive.main(["--out", str(tmp_path), "--jobs", "1"]) == 0
    assert {"derived/two.json", "postint_kernels/two.py", "postint_kernels/two.c"} <= set(tree(tmp_path))
    capsys.readouterr()
    monkeypatch.setattr(registry, "METHODS", {"one": one})
    assert derive.main(["--out", str(tmp_path), "--jobs", "1"]) == 0
    out = capsys.readouterr().out
    assert "two: no longer registered, its files removed" in out and "1 removed" in out
    assert not [k for k in tree(tmp_path) if "/two." in k]
    assert set(json.loads((tmp_path / "MANIFEST.json").read_text())["methods"]) == {"one"}
    assert json.loads(import_package(tmp_path).stdout) == ["one"]
    # the control: a run with the method still registered keeps its files
    monkeypatch.setattr(registry, "METHODS", {"one": one, "two": two})
    assert derive.main(["--out", str(tmp_path), "--jobs", "1"]) == 0
    assert "postint_kernels/two.py" in tree(tmp_path)
    assert derive.main(["--out", str(tmp_path), "--jobs", "1"]) == 0
    assert "removed" not in capsys.readouterr().out.split("make derive:")[-1]


def test_editing_one_definition_re_derives_that_method_only(tmp_path, monkeypatch, capsys):
    from derivations import derive, registry

    one, two = _good_copy("one"), _good_copy("two")
    monkeypatch.setattr(registry, "METHODS", {"one": one, "two": two})
    assert derive.main(["--out", str(tmp_path), "--verbose", "--jobs", "1"]) == 0
    out = capsys.readouterr().out
    assert "2 derived, 0 unchanged" in out
    assert "stages: derive" in out and "analysis: " in out  # VERBOSE: the cost per stage
    before = tree(tmp_path)
    monkeypatch.setitem(registry.METHODS, "two", dataclasses.replace(two, description=two.description + " (edited)"))
    assert derive.main(["--out", str(tmp_path), "--jobs", "1"]) == 0
    out = capsys.readouterr().out
    assert "one: unchanged, skipped" in out and "two: deriving" in out and "1 derived, 1 unchanged" in out
    after = tree(tmp_path)
    assert {k for k in after if after[k] != before.get(k)} >= {"derived/two.json", "postint_kernels/two.py"}
    assert all(after[k] == before[k] for k in after if "/one." in k)
