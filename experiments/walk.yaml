# yaml-language-server: $schema=../docs/schemas/walk.json
# A constant-COM-height walk of the HanSaRam-IX-like robot: seven steps of 4 cm.
# Run: hsrwalk simulate experiments/walk.yaml --out runs/walk
robot: ../data/robots/hsrix.yaml
cpg: ../data/cpg/paper-table3.yaml   # used by --condition cpg / cpg-feedback
condition: constant
gait:
  command:
    step_length: 0.04      # S [m]
    single_support: 0.8    # Tss [s] (paper)
    double_support: 0.4    # Tds [s] (paper)
  n_steps: 7               # paper: seven steps
  foot_height: 0.01        # cycloid lift [m]
seed: 0
