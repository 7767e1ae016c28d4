"""Experiments: grids of simulated runs, resumable, on local, process or Ray executors,
summarised like the paper's tables with plots."""
