"""``make derive``: walk the registry, derive, check, and write ``generated/``.

The only writer of ``generated/`` (except ``generated/report``, which the run
flow owns). A method is re-derived only when its inputs changed: its scheme
fingerprint and every file of the derive flow's folders, recorded in
``generated/MANIFEST.json``. Output is deterministic: the same bytes on every
run, machine and ``PYTHONHASHSEED``.

Usage: ``python -m derivations.derive [--method NAME] [--force] [--out DIR]``
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import time
from pathlib import Path

from postint.files import write_text

ROOT = Path(__file__).resolve().parent.parent
GENERATED = ROOT / "generated"
MANIFEST = "MANIFEST.json"



#: the derive flow's folders: every file in them is a derivation input, and nothing else is
DERIVE_FOLDERS = ("derivations", "src/postint/symbolic", "src/postint/codegen")


def _source_files() -> list[Path]:
    """Every file of the derive flow: the folders of :data:`DERIVE_FOLDERS` (templates included)."""
    files = []
    for folder in DERIVE_FOLDERS:
        for p in (ROOT / folder).rglob("*"):
            if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc":
                files.append(p)
    return sorted(set(files))


def inputs_hash(scheme) -> str:
    """sha256 of the scheme's fingerprint, the derive-flow sources and the SymPy version."""
    import sympy

    h = hashlib.sha256()
    h.update(scheme.fingerprint().encode())
    h.update(sympy.__version__.encode())
    for p in _source_files():
        h.update(p.relative_to(ROOT).as_posix().encode())
        h.update(p.read_bytes().replace(b"\r\n", b"\n"))
    return h.hexdigest()


def main(argv=None) -> int:
    from derivations.registry import METHODS
    from postint.symbolic import pipeline
    from postint.symbolic.checks import DerivationCheckError

    ap = argparse.ArgumentParser(prog="make derive", description=__doc__.splitlines()[0])
    ap.add_argument("--method", default="", help="derive only this method (default: all)")
    ap.add_argument("--force", action="store_true", help="re-derive even when nothing changed")
    ap.add_argument("--out", default=str(GENERATED), help="output folder (default: generated/)")
    args = ap.parse_args(argv)

    out = Path(args.out)
    if args.method and args.method not in METHODS:
        print(f"make derive: unknown METHOD={args.method!r}; known: {', '.join(METHODS)}", file=sys.stderr)
        return 2
    names = [args.method] if args.method else list(METHODS)

    manifest_path = out / MANIFEST
    manifest = json.loads(manifest_path.read_text()) if manifest_path.exists() else {"methods": {}}
    t_all = time.perf_counter()
    for name in names:
        scheme = METHODS[name]
        key = inputs_hash(scheme)
        entry = manifest["methods"].get(name)
        if (
            not args.force
            and entry
            and entry.get("inputs") == key
            and all((out / f).exists() for f in entry.get("files", []))
        ):
            print(f"  {name}: unchanged, skipped")
            continue
        t0 = time.perf_counter()
        print(f"  {name}: deriving ...", flush=True)
        try:
            files = pipeline.method_files(scheme)
        except DerivationCheckError as exc:
            print(f"make derive: check failed, nothing written for {name}: {exc}", file=sys.stderr)
            return 1
        for rel, text in sorted(files.items()):
            write_text(out / rel, text)
        manifest["methods"][name] = {"inputs": key, "files": sorted(files)}
        print(f"  {name}: {len(files)} files in {time.perf_counter() - t0:.1f} s", flush=True)
        # record progress after each method, so a later failure keeps what is done
        write_text(manifest_path, json.dumps(manifest, indent=2, sort_keys=True) + "\n")

    for rel, text in sorted(pipeline.package_files(METHODS).items()):
        write_text(out / rel, text)
    write_text(manifest_path, json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    print(f"make derive: done in {time.perf_counter() - t_all:.1f} s -> {out}")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    raise SystemExit(main())
