# yaml-language-server: $schema=../docs/schemas/experiment.json
# Stability under disturbance (issue 26): the paper's three conditions pushed and walked over
# uneven ground, the largest disturbance each survives per replicate, with paired intervals.
#   inward and outward (lateral), forward and backward (sagittal) pushes at the body's COM at mid
#   single support of step 3, rough ground (its largest height under the planned soles, one
#   ground per replicate), a single height step up.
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
    # pushes at mid single support of step 3 (the right foot supports), at the body's COM;
    # inward: toward the swing foot (+y here), outward: over the support foot's outer edge (-y)
    - {name: inward-push, kind: push, direction: inward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.0, high: 3.0, resolution: 0.02}      # N s
    - {name: outward-push, kind: push, direction: outward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.0, high: 3.0, resolution: 0.02}      # N s
    - {name: forward-push, kind: push, direction: forward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.0, high: 4.0, resolution: 0.02}      # N s
    - {name: backward-push, kind: push, direction: backward, point: body_com, step: 3,
       phase: 0.5, support: single, duration: 0.1, low: 0.0, high: 4.0, resolution: 0.02}
    # rough ground: one ground per replicate, seeded from the replicate's seed (the same for
    # every condition); amplitude: the largest |h| under the planned soles
    - {name: rough, kind: rough, correlation_length: 0.05, seed: 0, seeds: 1,
       low: 0.0, high: 0.04, resolution: 0.0005}                                     # m
    # step up: at 4 cm steps the 10 cm soles (footholds at x = 0, 0.04, ..., 0.24) cover every x
    # from -0.05 to 0.29 m, so no edge the walk reaches lies between footholds; the edge sits at
    # 0.10 m, under the soles planned at 0.08 (left) and 0.12 (right), accepted explicitly
    - {name: step-up, kind: step, distance: 0.1, allow_straddle: true,
       low: 0.0, high: 0.08, resolution: 0.001}                                      # m
record: false
backend: pool
