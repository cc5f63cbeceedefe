"""Input/output: frames and CSV time series, the reader of a finished run, the report."""
