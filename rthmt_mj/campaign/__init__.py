"""Campaigns: parameter sweeps and Monte-Carlo runs of scenarios, on a process pool or Dask.
Imports run (one scenario to a run folder) and everything below it; never the CLI."""
