# yaml-language-server: $schema=../docs/schemas/experiment.json
# Stability under disturbance: the paper's three conditions, the height-matched controls and
# the ablations, pushed and walked over uneven ground, every magnitude of each test's grid walked
# by every condition and replicate (robustness.search: grid), survival with binomial intervals.
#   inward and outward (lateral), forward and backward (sagittal) pushes at the body's COM at mid
#   single support of step 3, rough ground (its largest height under the planned soles, one
#   ground per replicate), a single height step up.
#   constant-mean / constant-low: constant COM height at the cpg walk's mean / lowest height;
#   cpg-com / cpg-foot: the CPG's COM height with the cycloid foot / its foot at constant height.
# A walk survives when it completes all seven steps without a fall and without the singularity,
# and advances at least half as far as planned.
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
conditions: [constant, constant-mean, constant-low, cpg-foot, cpg-com, cpg, cpg-feedback]
max_step: {low: 0.01, high: 0.12, resolution: 0.001, method: bisect}   # m
replicates: {n: 8, kind: model}   # robots and worlds drawn from the model-error ranges (seed 0)
robustness:
  step_length: 0.04              # m: a step every condition walks
  search: grid                   # every magnitude of every grid (bisect assumes monotone outcomes)
  tests:
    # pushes at mid single support of step 3 (the right foot supports), at the body's COM;
    # inward: toward the swing foot (+y here), outward: over the support foot's outer edge (-y)
    - {name: inward-push, kind: push, direction: inward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.4, high: 2.2, resolution: 0.04}      # N s
    - {name: outward-push, kind: push, direction: outward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 0.6, high: 2.4, resolution: 0.04}      # N s
    - {name: forward-push, kind: push, direction: forward, point: body_com, step: 3, phase: 0.5,
       support: single, duration: 0.1, low: 1.0, high: 3.2, resolution: 0.05}      # N s
    - {name: backward-push, kind: push, direction: backward, point: body_com, step: 3,
       phase: 0.5, support: single, duration: 0.1, low: 1.0, high: 3.4, resolution: 0.05}  # N s
    # rough ground: one ground per replicate, seeded from the replicate's seed (the same for
    # every condition); amplitude: the largest |h| under the planned soles
    - {name: rough, kind: rough, correlation_length: 0.05, seed: 0, seeds: 1,
       low: 0.0, high: 0.014, resolution: 0.0005}                                    # m
    # step up: at 4 cm steps the 10 cm soles (footholds at x = 0, 0.04, ..., 0.24) cover every x
    # from -0.05 to 0.29 m, so no edge the walk reaches lies between footholds; the edge sits at
    # 0.10 m, under the soles planned at 0.08 (left) and 0.12 (right), accepted explicitly
    - {name: step-up, kind: step, distance: 0.1, allow_straddle: true,
       low: 0.0, high: 0.012, resolution: 0.0005}                                    # m
record: false
backend: pool
