# yaml-language-server: $schema=../../docs/schemas/robot.json
# HanSaRam-IX-like humanoid (HSR-IX, Hong & Lee 2016, section 3).
# Paper: 52.8 cm tall, 5.5 kg, 6 DC motors with harmonic drives per leg, 4 FSRs per sole,
# Zc = 23.95 cm. Link lengths, hip spacing and foot size of HSR-IX are not public: the numbers marked
# "choice" are ours, plausible for a robot of this size (method notes, section 1), and can be edited.
# The torso height (height - leg stack) and torso mass (mass - both legs) are derived.
name: hsrix
height: 0.528            # paper: 52.8 cm
mass: 5.5                # paper: 5.5 kg
knee_margin: 0.002       # choice: the knee counts as stretched 2 mm before thigh+shank
legs:
  thigh_length: 0.10     # choice (method notes: thigh ~ shank ~ 10 cm)
  shank_length: 0.10     # choice
  ankle_height: 0.03     # choice (method notes: ankle-to-sole ~ 3 cm)
  hip_spacing: 0.07      # choice (method notes: hip joint spacing ~ 7 cm)
  masses:                # choice: ~0.9 kg per leg, motor blocks dominate (6 DC motors + HDs)
    hip_yaw: 0.10
    hip_roll: 0.18
    thigh: 0.22
    shank: 0.20
    ankle: 0.10
    foot: 0.12
  foot:                  # choice (method notes: foot ~ 10 x 6 cm); a box sole, never a mesh
    length: 0.10
    width: 0.06
    thickness: 0.01
    ankle_x_offset: 0.0
torso:
  width: 0.12            # choice: collision/inertia box of the lumped upper body
  depth: 0.08
  com_height: 0.09       # choice: puts the whole-body COM at Zc with the knees moderately bent
  com_x: 0.0
  com_y: 0.0             # set e.g. 0.003 for the real robot's left/right asymmetry
nominal:
  com_height: 0.2395     # paper: Zc = 23.95 cm
# Limits of harmonic-drive DC motors for a robot of this size (choice: a 20 W motor with a
# 100:1 harmonic drive gives several N*m continuous; walking needs ~2-4 N*m at the knee).
joints:
  hip_yaw:     {lower: -0.8, upper: 0.8, velocity: 6.0, torque: 3.0}
  hip_roll:    {lower: -0.6, upper: 0.6, velocity: 6.0, torque: 6.0}
  hip_pitch:   {lower: -1.8, upper: 1.0, velocity: 6.0, torque: 6.0}
  knee:        {lower: -0.05, upper: 2.4, velocity: 6.0, torque: 8.0}
  ankle_pitch: {lower: -1.2, upper: 1.2, velocity: 6.0, torque: 6.0}
  ankle_roll:  {lower: -0.6, upper: 0.6, velocity: 6.0, torque: 4.0}
