# yaml-language-server: $schema=../docs/schemas/experiment.json
# Sim-to-sim: experiments/paper.yaml with the MuJoCo engine (hsrwalk.sim.engines.mujoco_engine); every other
# setting is the same. Compare with a run of experiments/paper.yaml (PyBullet).
# Hong & Lee 2016, section 3: the three walking experiments on the HanSaRam-IX-like robot.
#   1. constant COM height, cycloid swing foot;
#   2. vertical COM and foot motions from the CPG, no feedback (k_com = k_foot = 0);
#   3. the same with the GRF feedback of eq. (7).
# For each: the maximum step length (raised until the knee-stretch singularity or a fall), then the
# seven-step walk that gives f and the ZMP variance. The feedback condition walks at the step length
# of the one without feedback, as in the paper; a second table compares all three at one step length.
# Run: hsrwalk run-experiment experiments/paper-mujoco.yaml --out runs/paper-mujoco
robot: ../data/robots/hsrix-calibrated.yaml   # legs calibrated so that (1) reaches the paper's 5.5 cm
cpg: ../data/cpg/optimized-table3-gains.yaml   # the shipped optimisation, with Table 3's feedback gains
gait:
  command: {single_support: 0.8, double_support: 0.4}   # Tss, Tds [s] (paper); S is set by the protocols
  n_steps: 7
conditions: [constant, cpg, cpg-feedback]
max_step: {low: 0.01, high: 0.12, resolution: 0.001, method: bisect}   # m
feedback_step: same-as-cpg
common_step: null               # the largest step that every condition reaches
perturbations:
  - {name: nominal, seed: 0}
backend: pool
sim: {engine: mujoco}          # the physics engine; all other sim settings as in paper.yaml
