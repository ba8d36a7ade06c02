"""Benchmarks (``make bench``): the kernels' throughput and error against run time.

Each benchmark is a module of this package with ``DESCRIPTION`` and
``main(argv) -> int``, listed in :data:`postint.bench.__main__.BENCHMARKS`.
"""
