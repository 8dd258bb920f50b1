"""The PyBullet world, its FSR-like sensors, and the 5 ms walking loop."""
