# Parallel scaling of `chaingrasp experiment` (BENCHMARKS.md, "Experiments in parallel"):
# 6 models x 2 rules x 2 ratios x 6 seeds = 144 runs, each checked on 2000 sampled grasps.
name: jobs-scaling
models:
  - path: ../models/paper-2link.urdf
  - path: ../models/paper-3link.urdf
  - path: ../models/paper-4link-a.urdf
  - path: ../models/paper-4link-b.urdf
  - path: ../models/stapler.urdf
  - path: ../models/pliers.urdf
seeds: {count: 6, start: 1}
rule: [paper, primitive]
min_quality_ratio: [1.0, 0.5]
verify: 2000
