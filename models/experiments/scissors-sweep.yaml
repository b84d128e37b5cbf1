# Opening angle of the scissors against friction: does a force-closure grasp exist, how good is
# it, how large are its regions? 5 angles x 2 friction coefficients x 4 seeds = 40 runs.
name: scissors-sweep
output: ../../results/scissors-sweep
models:
  - path: ../scissors.urdf
    joints:
      pivot: {from: -0.3, to: 0.5, steps: 5}
mu: [0.3, 0.5]
seeds: {count: 4}
contacts: auto
rule: primitive
min_quality_ratio: 1.0
verify: 200
crosscheck: true
save: {json: false, svg: false}
