# yaml-language-server: $schema=../docs/schemas/experiment.json
# Hong & Lee 2016, section 3, on the uncalibrated HanSaRam-IX-like robot (thigh = shank = 10 cm,
# our choice). Same protocol as experiments/paper.yaml.
# Run: hsrwalk run-experiment experiments/paper-uncalibrated.yaml
robot: ../data/robots/hsrix.yaml
cpg: ../data/cpg/paper-table3.yaml
gait:
  command: {single_support: 0.8, double_support: 0.4}   # S is set by the protocols
  n_steps: 7
conditions: [constant, cpg, cpg-feedback]
max_step: {low: 0.01, high: 0.16, resolution: 0.001, method: bisect}   # m
feedback_step: same-as-cpg      # the paper walked the feedback condition at the no-feedback step
common_step: null               # the largest step that every condition reaches
perturbations:
  - {name: nominal, seed: 0}
backend: pool
