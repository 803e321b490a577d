"""The run: backend start-up, the time step over the scheme's kernels, the simulation with its
probe/snapshot/checkpoint schedule, progress and the live view."""
