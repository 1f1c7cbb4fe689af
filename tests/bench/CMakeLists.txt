# Benchmarks (not tests): throughput on fixed cases. See tests/bench/README.md.
