"""Run folders: incremental time series, summary.json, reports, Rerun, trip analysis.
Imports scenario, scaling and errors; never the engine or a procedure (what a report draws
comes in its arguments)."""
from .timeseries import TimeSeriesWriter, read_timeseries
from .run_dir import RunDir, new_run_dir

__all__ = ["TimeSeriesWriter", "read_timeseries", "RunDir", "new_run_dir"]
