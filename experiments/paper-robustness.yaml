# yaml-language-server: $schema=../docs/schemas/experiment.json
# Stability under disturbance (issue 26): the paper's three conditions pushed and walked over
# uneven ground, the largest disturbance each survives per replicate, with paired intervals.
#   lateral push, forward and backward (sagittal) pushes at mid single support of step 3,
#   rough ground (its largest height), a single height step up.
# A walk survives when it completes all seven steps without a fall and without the singularity.
# The replicates are drawn robots (kind: model): micro-perturbed copies of one robot all survive
# the same pushes to the grid's resolution, so their intervals would say nothing.
# Run: hsrwalk run-experiment experiments/paper-robustness.yaml --out runs/robustness
#      (--engine pybullet for PyBullet: about 15 times slower per walk)
robot: ../data/robots/hsrix-calibrated.yaml
cpg: ../data/cpg/optimized-table3-gains.yaml
sim: {engine: mujoco}
gait:
  command: {single_support: 0.8, double_support: 0.4}   # Tss, Tds [s] (paper)
  n_steps: 7
conditions: [constant, cpg, cpg-feedback]
max_step: {low: 0.01, high: 0.12, resolution: 0.001, method: bisect}   # m
replicates: {n: 8, kind: model}   # robots and worlds drawn from the model-error ranges (seed 0)
robustness:
  step_length: 0.04              # m: a step every condition walks
  fraction: 0.9
  tests:
    - {name: lateral-push, kind: push, direction: [0, 1, 0], step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.0, high: 3.0, resolution: 0.02}       # N s
    - {name: forward-push, kind: push, direction: [1, 0, 0], step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.0, high: 4.0, resolution: 0.02}       # N s
    - {name: backward-push, kind: push, direction: [-1, 0, 0], step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.0, high: 4.0, resolution: 0.02}       # N s
    - {name: rough, kind: rough, correlation_length: 0.05, seed: 0,
       low: 0.0, high: 0.04, resolution: 0.0005}                                     # m
    - {name: step-up, kind: step, distance: 0.1, low: 0.0, high: 0.08, resolution: 0.001}  # m
record: false
backend: pool
