# Planning benchmarks.
