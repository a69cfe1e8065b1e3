"""Calibration: spec parameters fitted to logged drives or measured figures, saved as a new
architecture."""
