"""An imported biped (URDF or MJCF): its spec found in the file alone, its description read into
pinocchio and reduced to 12 leg joints, the cleaned URDF both engines load, and the parametric
equivalent the walk code reads."""
