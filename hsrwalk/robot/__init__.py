"""The robot: URDF generated from the spec, the pinocchio model, leg IK and COM tracking."""
