"""Calibration tools around a run (not part of the time loop)."""
