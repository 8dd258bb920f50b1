# yaml-language-server: $schema=../../docs/schemas/imported.json
# TALOS (example-robot-data on PyPI, talos_reduced.urdf): the 12 leg joints found from the sole
# frames up; torso, arms, grippers and head locked at the SRDF's half_sitting state.
kind: imported
name: talos
description: package://example-robot-data/robots/talos_data/robots/talos_reduced.urdf
base_link: base_link
legs:
  left:
    sole: {frame: left_sole_link, length: 0.2, width: 0.1}
  right:
    sole: {frame: right_sole_link, length: 0.2, width: 0.1}
posture:
  srdf: package://example-robot-data/robots/talos_data/srdf/talos.srdf
  state: half_sitting
