"""``make derive``: determinism, single-method runs, skipping, failures (issue 2)."""

import os
import subprocess
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parent.parent


def run_derive(*args, seed="0", cwd=ROOT):
    env = dict(os.environ, PYTHONHASHSEED=seed)
    return subprocess.run(
        [sys.executable, "-m", "derivations.derive", *args],
        cwd=cwd, env=env, capture_output=True, text=True, timeout=600,
    )


def tree(folder: Path) -> dict:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_pi3_alone_is_byte_identical_under_different_hash_seeds(tmp_path):
    # the full-registry comparison with the committed tree is test_generated_fresh.py
    a, b = tmp_path / "a", tmp_path / "b"
    for out, seed in ((a, "1"), (b, "4242")):
        r = run_derive("--force", "--method", "pi3", "--out", str(out), seed=seed)
        assert r.returncode == 0, r.stderr
    ta, tb = tree(a), tree(b)
    assert ta.keys() == tb.keys()
    differing = [k for k in ta if ta[k] != tb[k]]
    assert not differing, f"output depends on PYTHONHASHSEED: {differing}"
    assert "derived/pi3.json" in ta and "derived/trapezoidal.json" not in ta


def test_unchanged_method_is_skipped(tmp_path):
    r = run_derive("--method", "trapezoidal", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "trapezoidal: 0 files" not in r.stdout and "deriving" in r.stdout
    r = run_derive("--method", "trapezoidal", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "trapezoidal: unchanged, skipped" in r.stdout
    # a deleted output makes it re-derive even without FORCE
    (tmp_path / "derived" / "trapezoidal.json").unlink()
    r = run_derive("--method", "trapezoidal", "--out", str(tmp_path))
    assert "trapezoidal: deriving" in r.stdout and (tmp_path / "derived" / "trapezoidal.json").exists()


def test_unknown_method_is_a_clear_error(tmp_path):
    r = run_derive("--method", "no_such_method", "--out", str(tmp_path))
    assert r.returncode == 2
    assert "unknown METHOD='no_such_method'" in r.stderr and "pi3" in r.stderr
    assert not any(tmp_path.iterdir())


def test_failed_check_stops_derive_and_writes_nothing(tmp_path, monkeypatch, capsys):
    import sympy as sp

    from derivations import derive, registry
    from postint.symbolic.methods.interpolants import LinearLagrange
    from postint.symbolic.methods.quadrature import one_point
    from postint.symbolic.methods.postintegration import INTERPOLATED, Scheme

    half = sp.Rational(1, 2)
    bad = Scheme("bad", LinearLagrange(), one_point(half, 1), one_point(half, 1), INTERPOLATED,
                 expected={"beta": sp.Rational(1, 6)})
    monkeypatch.setitem(registry.METHODS, "bad", bad)
    assert derive.main(["--method", "bad", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "check failed, nothing written for bad" in err and "beta" in err
    assert not (tmp_path / "derived" / "bad.json").exists()
