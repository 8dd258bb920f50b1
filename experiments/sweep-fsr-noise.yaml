# yaml-language-server: $schema=../docs/schemas/sweep.json
# Noisy FSRs: does the GRF feedback, which reads |F_l + F_r - m g| from them, then behave as the
# paper's? The noise sigma is the one unknown, calibrated to the paper's one datum, the
# constant-height f of 15341 N (hsrwalk calibrate --fsr-noise: sigma = 4.3228 N per reading,
# data/calibration/fsr-noise.json). The CPG is the paper's Table 3, gains included.
# Run: hsrwalk sweep experiments/sweep-fsr-noise.yaml --out runs/fsr-noise
experiment: paper-table3.yaml
cases:
  ideal-fsr:  {sim.fsr.noise: 0.0}
  noisy-fsr:  {sim.fsr.noise: 4.3228}
grid:
  condition: [constant, cpg, cpg-feedback]
step_length: 0.055
replicates: 8
backend: pool
