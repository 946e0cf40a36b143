"""The default experiment ``trajectory``: no instrument, no metrics beyond the generic ones every run gets
(:func:`lmpsed.analysis.trajectory_metrics`: final position and velocity of every single grain)."""
NAME = "trajectory"
