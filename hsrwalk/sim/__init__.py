"""Simulation, along the data's path through one walk.

- :mod:`~hsrwalk.sim.engines`: the physics engines (PyBullet, MuJoCo and its compiled native
  layer), the ground's heights, and the FSR-like sensing every engine reports;
- :mod:`~hsrwalk.sim.disturb`: the pushes, placed on the walk's own pattern as it unfolds, and
  the force kernel both walk loops apply;
- :mod:`~hsrwalk.sim.walk`: one walk at the paper's 5 ms sample (pattern, vertical motion, COM
  tracking, physics, scoring, tracing), in Python and in one compiled MuJoCo loop.
"""
