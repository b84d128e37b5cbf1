# The streaming benchmark of BENCHMARKS.md ("Experiments that stream"): 100,000 runs of
# Algorithm 1's first grasp (objective first, no verification) on two tools, two seeds' worth of
# rows per second on two cores. Run with --out and /usr/bin/time -v for the peak memory.
name: stream-100k
models:
  - path: ../models/scissors.urdf
  - path: ../models/stapler.urdf
mu: 0.5
seeds: {count: 50000}
objective: first
rule: primitive
min_quality_ratio: 1.0
verify: 0
save: {json: false, svg: false}
