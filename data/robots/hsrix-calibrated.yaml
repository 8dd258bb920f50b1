# yaml-language-server: $schema=../../docs/schemas/robot.json
# Calibrated by `hsrwalk calibrate --target-cm 5.5`: thigh and shank of the robot in
# experiments/paper-uncalibrated.yaml scaled by 0.945267, so that the constant-COM-height
# condition's maximum step is 5.50 cm (paper: 5.5 cm). Everything else as in the
# uncalibrated spec (see data/robots/hsrix.yaml for where each number comes from).
# Walks on the default compliant sole pads; the maximum step is the largest that 90 % of the
# 8 paired replicates complete.
name: hsrix
height: 0.528
mass: 5.5
legs:
  thigh_length: 0.094526749
  shank_length: 0.094526749
  ankle_height: 0.03
  hip_spacing: 0.07
  masses:
    hip_yaw: 0.1
    hip_roll: 0.18
    thigh: 0.22
    shank: 0.2
    ankle: 0.1
    foot: 0.12
  foot:
    length: 0.1
    width: 0.06
    thickness: 0.01
    ankle_x_offset: 0.0
torso:
  width: 0.12
  depth: 0.08
  com_height: 0.09
  com_x: 0.0
  com_y: 0.0
joints:
  hip_yaw:
    lower: -0.8
    upper: 0.8
    velocity: 6.0
    torque: 3.0
  hip_roll:
    lower: -0.6
    upper: 0.6
    velocity: 6.0
    torque: 6.0
  hip_pitch:
    lower: -1.8
    upper: 1.0
    velocity: 6.0
    torque: 6.0
  knee:
    lower: -0.05
    upper: 2.4
    velocity: 6.0
    torque: 8.0
  ankle_pitch:
    lower: -1.2
    upper: 1.2
    velocity: 6.0
    torque: 6.0
  ankle_roll:
    lower: -0.6
    upper: 0.6
    velocity: 6.0
    torque: 4.0
nominal:
  com_height: 0.2395
  foot_spacing: null
knee_margin: 0.002
