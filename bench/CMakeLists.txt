# Benchmarks are added by the modules that need them.
