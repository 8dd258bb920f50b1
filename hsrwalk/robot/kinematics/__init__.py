"""Per-sample kinematics: 6-DoF leg IK (closed form where it applies, Levenberg-Marquardt
elsewhere), whole-body COM tracking, the tree's COM and rotations; numba kernels that the Python and
the compiled walk loops both call."""
