"""The laboratory experiments the thesis reproduces, as comparisons of a run with the
measurements (and the thesis' SPHysics results): one module per experiment, each offering
``CASE``, ``TITLE``, ``NEEDS`` (the series its report reads) and
``compare(run, figdir) → (intro, rows, figures, notes)``."""
from __future__ import annotations

import importlib

EXPERIMENTS = ("hsiao_lin2010", "ramsden1993", "esteban2008")


def get(case_name: str):
    """The experiment module of a built-in case, or None if the case is no experiment."""
    if case_name not in EXPERIMENTS:
        return None
    return importlib.import_module(f"{__name__}.{case_name}")
