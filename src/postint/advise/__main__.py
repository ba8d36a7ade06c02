"""``python -m postint.advise``: the advice on the command line.

Example::

    python -m postint.advise --modes 0.5:40 --load 1.8:2.2 --xi 0.02 --duration 60 --tol 1e-3

Frequencies are in rad/s (``--hz`` for Hz). ``--matrices FILE.npz`` (arrays ``M``
and ``K``) with ``--cutoff W`` takes a structure's modes instead of ``--modes``.
Methods as ``name`` or ``name(k=v,...)`` / ``name:k=v,...``. Bad input exits
with status 2 and a message naming the argument.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from postint.advise import table
from postint.advise.advice import NoStepError, advise


def _band(name: str, text: str, scale: float) -> tuple[float, float]:
    parts = text.split(":")
    if len(parts) != 2 or not all(p.strip() for p in parts):
        raise ValueError(f"--{name} must be LOW:HIGH, got {text!r}")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"--{name} must be two numbers LOW:HIGH, got {text!r}") from None
    return lo * scale, hi * scale


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m postint.advise",
        description="Which method and which step: the largest dt per method that keeps the response error within tol.",
    )
    ap.add_argument("--modes", help="band of natural frequencies to resolve, LOW:HIGH (rad/s, or Hz with --hz)")
    ap.add_argument("--matrices", help="instead of --modes: an .npz file with arrays M and K (a structure)")
    ap.add_argument("--cutoff", type=float, default=math.inf, help="with --matrices: the highest mode kept (default all)")
    ap.add_argument("--load", required=True, help="band of load frequencies, LOW:HIGH")
    ap.add_argument("--tol", type=float, required=True, help="relative response error allowed, 0 < tol < 1")
    ap.add_argument("--duration", type=float, required=True, help="simulated time (s)")
    ap.add_argument("--xi", type=float, default=0.0, help="modal damping ratio (default 0)")
    ap.add_argument("--rayleigh", help="Rayleigh coefficients A0,A1 instead of --xi (xi = A0/(2 omega) + A1 omega/2)")
    ap.add_argument("--methods", nargs="+", help="methods to consider (default: every registered one)")
    ap.add_argument("--hz", action="store_true", help="frequencies in Hz (input and table)")
    ap.add_argument("--json", action="store_true", help="print the result as JSON instead of the table")
    ap.add_argument("--figure", help="write the error-against-dt figure to this PNG file")
    return ap


def main(argv=None) -> int:
    ap = _parser()
    args = ap.parse_args(argv)
    scale = 2.0 * math.pi if args.hz else 1.0
    try:
        if (args.modes is None) == (args.matrices is None):
            raise ValueError("give either --modes LOW:HIGH or --matrices FILE.npz")
        if args.matrices is not None:
            try:
                data = np.load(args.matrices)
                M, K = data["M"], data["K"]
            except (OSError, KeyError, ValueError) as exc:
                raise ValueError(f"--matrices {args.matrices!r}: an .npz file with arrays M and K is needed ({exc})") from None
            modes = (M, K, args.cutoff * scale)
        else:
            modes = _band("modes", args.modes, scale)
        load = _band("load", args.load, scale)
        rayleigh = None
        if args.rayleigh is not None:
            try:
                rayleigh = tuple(float(x) for x in args.rayleigh.split(","))
            except ValueError:
                raise ValueError(f"--rayleigh must be A0,A1, got {args.rayleigh!r}") from None
        result = advise(modes=modes, load=load, tol=args.tol, duration=args.duration, xi=args.xi,
                        methods=args.methods, rayleigh=rayleigh)
    except NoStepError as exc:
        print(f"postint.advise: {exc}", file=sys.stderr)
        if args.json:
            print(json.dumps(exc.result, indent=2))
        return 1
    except (ValueError, TypeError) as exc:
        print(f"postint.advise: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(table.text(result, hz=args.hz))
    if args.figure:
        from postint.advise import figure

        figure.plot(result, args.figure)
        print(f"figure: {args.figure}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
