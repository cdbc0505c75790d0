# Benchmarks arrive with the rollout.
