"""Disturbances the controller does not know of: pushes placed on the walk's own pattern and the
force kernel both walk loops apply (terrain is built into the engines' ground,
:mod:`~hsrwalk.sim.engines.terrain`)."""
