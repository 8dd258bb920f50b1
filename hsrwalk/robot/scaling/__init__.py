"""The paper's parameters scaled from HSR-IX to another robot by Froude similarity, and the
starting walk, experiment and optimisation specs written for it (``hsrwalk robot scale``)."""
