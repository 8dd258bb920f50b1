# yaml-language-server: $schema=../docs/schemas/experiment.json
# Model uncertainty with the paper's Table 3 CPG: experiments/paper-table3.yaml with the 18 model
# replicates of experiments/paper-model.yaml (the same drawn robots and worlds).
# Hong & Lee 2016, section 3, with the paper's own Table 3 CPG parameters.
#   1. constant COM height, cycloid swing foot;
#   2. vertical COM and foot motions from the CPG, no feedback (k_com = k_foot = 0);
#   3. the same with the GRF feedback of eq. (7).
# For each: the maximum step length (raised until the knee-stretch singularity or a fall), then the
# seven-step walk that gives f and the ZMP variance. The feedback condition walks at the step length
# of the one without feedback, as in the paper; a second table compares all three at one step length.
# Run: hsrwalk run-experiment experiments/paper-model-table3.yaml [--engine mujoco]
robot: ../data/robots/hsrix-calibrated.yaml   # legs calibrated so that (1) reaches the paper's 5.5 cm
cpg: ../data/cpg/paper-table3.yaml            # the paper's Table 3 instead of our optimisation
gait:
  command: {single_support: 0.8, double_support: 0.4}   # Tss, Tds [s] (paper); S is set by the protocols
  n_steps: 7
conditions: [constant, constant-mean, constant-low, cpg-foot, cpg-com, cpg, cpg-feedback]
# constant-mean / constant-low: constant COM height at the cpg walk's mean / lowest height;
# cpg-foot / cpg-com: the CPG's foot at constant COM height / its COM with the cycloid foot
max_step: {low: 0.01, high: 0.12, resolution: 0.001, method: bisect, walk_at: nominal, window: 15}   # m
# walk_at: the protocols walk the nominal robot's (replicate 0's) maximum steps, as the default run; window: grid steps
# the replicates may take below replicate 0's maximum (PyBullet's drawn robots fall at random steps)
feedback_step: same-as-cpg
common_step: null               # the largest step that every condition reaches
perturbations:
  - {name: nominal, seed: 0}
backend: pool
replicates:
  kind: model     # each replicate a robot and world drawn from the ranges below; replicate 0 nominal
  controller_model: nominal   # the drawn robot is the plant; the controller keeps the nominal model
  n: 18      # 18 drawn robots: one (replicate 11) meets the knee singularity, so n >= 16 pairs
  seed: 0
  model:
    distribution: uniform   # within +- each half-width
    com_offset: 0.003       # m, torso COM in x and in y
    link_mass: 0.05         # each of the 13 links' masses, +-5 %
    pad_stiffness: 0.25     # sole pads' Young's modulus, +-25 %
    pad_damping: 0.25       # sole pads' viscosity, +-25 %
    servo_gain: 0.20        # position-servo gain Kp, +-20 %
    friction: 0.20          # floor friction coefficient, +-20 %
    thigh_length: 0.002     # m, both legs' thigh, +-2 mm (the legs' lengths are reconstructed)
    shank_length: 0.002     # m, both legs' shank, +-2 mm
    hip_spacing: 0.002      # m, +-2 mm
    ankle_height: 0.002     # m, +-2 mm
    foot_length: 0.005      # m, the sole's length, +-5 mm
    foot_width: 0.005       # m, the sole's width, +-5 mm
    joint_offset: 0.0087266 # rad, each joint's encoder zero, +-0.5 deg
    fsr_noise: 0.0          # N; the calibrated 4.32 N would make f 98 % noise (see the docs)
    fsr_gain: 0.05          # each sole's FSR gain error, +-5 % (tared standing: it scales the sensed error)
    joint_damping: 0.30     # each joint's damping, +-30 % (HSR-IX's nominal is 0: nothing to scale)
    joint_friction: 0.30    # each joint's friction, +-30 % (HSR-IX's nominal is 0: nothing to scale)
