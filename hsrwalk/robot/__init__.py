"""The robot a walk drives, in three concerns and four shared modules.

- :mod:`~hsrwalk.robot.kinematics`: the per-sample kinematics (closed-form and numeric leg IK, COM
  tracking, the tree's COM, rotations), compiled with numba;
- :mod:`~hsrwalk.robot.importing`: a biped's URDF or MJCF read, reduced to its 12 leg joints and
  turned into a spec (``hsrwalk robot import``);
- :mod:`~hsrwalk.robot.scaling`: the paper's parameters scaled to another robot by Froude
  similarity (``hsrwalk robot scale``);
- :mod:`~hsrwalk.robot.urdf` (the URDF generated from a parametric spec),
  :mod:`~hsrwalk.robot.model` (its pinocchio model), :mod:`~hsrwalk.robot.inputs` (the one door
  from a robot spec of either kind to the engines) and :mod:`~hsrwalk.robot.sides` (the legs'
  names).
"""
