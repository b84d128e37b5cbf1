# The two ICR rules and two quality ratios on the paper-like chains and two tools:
# 6 models x 2 rules x 2 ratios x 3 seeds = 72 runs, each checked on 200 sampled grasps.
name: rules-and-ratios
output: ../../results/rules-and-ratios
models:
  - path: ../paper-2link.urdf
  - path: ../paper-3link.urdf
  - path: ../paper-4link-a.urdf
  - path: ../paper-4link-b.urdf
  - path: ../stapler.urdf
  - path: ../pliers.urdf
mu: 0.5
seeds: [1, 2, 3]
rule: [paper, primitive]
min_quality_ratio: [1.0, 0.5]
verify: 200
crosscheck: true
