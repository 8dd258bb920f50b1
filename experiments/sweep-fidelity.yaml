# yaml-language-server: $schema=../docs/schemas/sweep.json
# The sources of chaos and of fidelity, one at a time (issue: walks that are not chaotic).
# Every case changes one thing from the default spec; every case walks the three conditions at
# the common step of 5.5 cm with 4 paired replicates (seeded 1 um / 1 urad perturbations).
# The CPG is the paper's Table 3, so that this study does not depend on our optimisation. The
# noisy-FSR variant, calibrated to the paper's constant-height f, is experiments/sweep-fsr-noise.yaml.
# Run: hsrwalk sweep experiments/sweep-fidelity.yaml --out runs/fidelity
experiment: paper-table3.yaml
cases:
  default:          {sim.contact.model: compliant}
  rigid:            {sim.contact.model: rigid}
  pads-E-0.4MPa:    {sim.contact.pad.youngs_modulus: 4.0e+5}
  pads-E-6.4MPa:    {sim.contact.pad.youngs_modulus: 6.4e+6}
  pads-eta-1kPas:   {sim.contact.pad.viscosity: 1.0e+3}
  pads-eta-16kPas:  {sim.contact.pad.viscosity: 1.6e+4}
  touchdown-eased:  {gait.foot_touchdown: eased}
  physics-0.5ms:    {sim.time_step: 0.0005}
  physics-2.5ms:    {sim.time_step: 0.0025}
  solver-20it:      {sim.solver_iterations: 20}
  solver-100it:     {sim.solver_iterations: 100}
  fsr-lag-30Hz:     {sim.fsr.bandwidth: 30.0}
  fsr-adc-0.1N:     {sim.fsr.resolution: 0.1}
  servo-kp-0.1:     {sim.position_gain: 0.1}
  servo-kp-1.0:     {sim.position_gain: 1.0}
grid:
  condition: [constant, cpg, cpg-feedback]
step_length: 0.055
replicates: {n: 4, kind: seeded, com_offset: 1.0e-6, posture_offset: 1.0e-6}
backend: pool
