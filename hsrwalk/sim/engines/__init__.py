"""The physics engines behind one interface (:class:`~hsrwalk.sim.engines.engine.Engine`): PyBullet,
MuJoCo (with its C step called from numba), the ground's height grid, the FSR-like sensors, and the
standing check."""
