"""Studies: the runs of every combination of architectures, tests, strategies and regen."""
