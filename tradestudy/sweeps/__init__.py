"""Sweeps: an architecture varied over one to three spec parameters, with a Pareto front."""
