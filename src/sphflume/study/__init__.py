"""Parameter studies: a plan of points (``plan``), each run where Dask puts it (``point``,
``cluster``), tabulated and reported (``quantities``, ``table``); ``sweep`` runs them all."""
from sphflume.study.plan import Plan, parse_vary, read_sweep_file
from sphflume.study.sweep import sweep
from sphflume.study.table import Table

__all__ = ["Plan", "Table", "parse_vary", "read_sweep_file", "sweep"]
