# yaml-language-server: $schema=../../docs/schemas/imported.json
# Romeo (example-robot-data, romeo_description/urdf/romeo.urdf), imported by `hsrwalk robot import`
# with no hand edit (issue 37); bent knees at 92 % of the leg's reach.
kind: imported
name: romeo
description: package://example-robot-data/robots/romeo_description/urdf/romeo.urdf
package_dirs: []
base_link: body
legs:
  left:
    joints:
    - LHipYaw
    - LHipRoll
    - LHipPitch
    - LKneePitch
    - LAnklePitch
    - LAnkleRoll
    sole:
      frame: l_sole
      parent: null
      xyz:
      - 0.0
      - 0.0
      - 0.0
      rpy:
      - 0.0
      - 0.0
      - 0.0
      length: 0.1778
      width: 0.1119
      thickness: 0.01
  right:
    joints:
    - RHipYaw
    - RHipRoll
    - RHipPitch
    - RKneePitch
    - RAnklePitch
    - RAnkleRoll
    sole:
      frame: r_sole
      parent: null
      xyz:
      - 0.0
      - 0.0
      - 0.0
      rpy:
      - 0.0
      - 0.0
      - 0.0
      length: 0.1778
      width: 0.1119
      thickness: 0.01
  root: null
posture:
  srdf: null
  state: null
  keyframe: null
  joints:
    LHipYaw: 0.0
    LHipRoll: 0.0
    LHipPitch: -0.4898
    LKneePitch: 0.8217
    LAnklePitch: -0.332
    LAnkleRoll: 0.0
    RHipYaw: 0.0
    RHipRoll: 0.0
    RHipPitch: -0.4898
    RKneePitch: 0.8217
    RAnklePitch: -0.332
    RAnkleRoll: 0.0
  com_height: null
knee_margin: 0.002
base_com_offset:
- 0.0
- 0.0
