# yaml-language-server: $schema=../docs/schemas/experiment.json
# experiments/paper.yaml repeated over mass asymmetries (the real HSR-IX's left and right GRFs differ),
# so that each finding comes with its spread.
# Run: hsrwalk run-experiment experiments/paper-repeats.yaml
robot: ../data/robots/hsrix-calibrated.yaml
cpg: ../data/cpg/optimized.yaml
gait:
  command: {single_support: 0.8, double_support: 0.4}
  n_steps: 7
max_step: {low: 0.01, high: 0.12, resolution: 0.001, method: bisect}
perturbations:
  - {name: nominal, seed: 0}
  - {name: com-left-3mm, seed: 0, torso_com_y: 0.003}     # m
  - {name: com-right-3mm, seed: 0, torso_com_y: -0.003}
  - {name: com-front-3mm, seed: 0, torso_com_x: 0.003}
  - {name: com-back-3mm, seed: 0, torso_com_x: -0.003}
replicates: 4     # per named perturbation: 5 x 4 paired walks per condition
backend: pool
