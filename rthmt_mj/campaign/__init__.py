"""Campaigns: parameter sweeps and Monte-Carlo runs of scenarios, on a process pool or Dask."""
