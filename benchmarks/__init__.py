"""Side-by-side benchmarks of contactmech against the tools users would pick instead.

Run from the repository root as modules, e.g. ``python -m benchmarks.bench_lcp``.
"""
