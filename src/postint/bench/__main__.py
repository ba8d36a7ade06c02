"""``make bench``: run every benchmark in :data:`BENCHMARKS`, or those named.

Usage: ``python -m postint.bench [NAME ...] [-- ARGS for each]``
"""

from __future__ import annotations

import importlib
import sys
import time

#: benchmark modules of ``postint.bench``, run in this order (each has ``main(argv) -> int``)
BENCHMARKS = ["throughput", "work_precision", "direct"]


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1 :]
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        for name in BENCHMARKS:
            mod = importlib.import_module(f"postint.bench.{name}")
            print(f"  {name}: {mod.DESCRIPTION}")
        return 0
    unknown = [a for a in argv if a not in BENCHMARKS]
    if unknown:
        print(f"make bench: unknown benchmark(s) {', '.join(unknown)}; known: {', '.join(BENCHMARKS)}", file=sys.stderr)
        return 2
    status = 0
    for name in argv or BENCHMARKS:
        mod = importlib.import_module(f"postint.bench.{name}")
        print(f"== {name}: {mod.DESCRIPTION}", flush=True)
        t0 = time.perf_counter()
        status = max(status, int(mod.main(extra) or 0))
        print(f"== {name}: {time.perf_counter() - t0:.1f} s", flush=True)
    return status


if __name__ == "__main__":
    raise SystemExit(main())
