"""Run folders: incremental time series, summary.json, report.png."""
from .timeseries import TimeSeriesWriter, read_timeseries
from .run_dir import RunDir, new_run_dir

__all__ = ["TimeSeriesWriter", "read_timeseries", "RunDir", "new_run_dir"]
