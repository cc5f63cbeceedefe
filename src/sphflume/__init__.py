"""sphflume: a numerical wave flume on weakly-compressible SPH.

The API is small: load a case, make a simulation, run it, read what it wrote::

    import sphflume
    case = sphflume.load_case("dambreak")          # a built-in name or a TOML file
    result = sphflume.Simulation(case, out_dir="out").run()
    last = result.frame(-1)                         # arrays of the last output frame

and a parameter study is one call, on every core or a Dask cluster::

    table = sphflume.sweep("hsiao_lin2010", vary={"resolution.coef_h": [0.92, 1.0, 1.3]})
"""
__version__ = "0.1.0"

from sphflume.setup.case import Case, CaseError, builtin_cases, load_case  # noqa: E402
from sphflume.simulation import RunResult, Simulation, check, read_results  # noqa: E402
from sphflume.engine.watch import Unstable  # noqa: E402
from sphflume.engine.model import Model  # noqa: E402

__all__ = ["Case", "CaseError", "builtin_cases", "load_case", "Simulation", "RunResult",
           "read_results", "check", "Unstable", "Model", "sweep", "__version__"]


def __getattr__(name):
    # the study layer (Dask, the reports' figures) is imported only when a sweep is asked for
    if name == "sweep":
        from sphflume.study.sweep import sweep
        return sweep
    raise AttributeError(f"module 'sphflume' has no attribute {name!r}")
