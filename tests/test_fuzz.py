"""Property-based fuzzing of the case files (Hypothesis): built-in cases mutated at random —
a value replaced by one of another type, a non-finite or out-of-range number, a bad name or
shape, a key removed or one added — must be refused by `check` with a CaseError and nothing
else; what `check` accepts must run its first 10 steps without an exception other than a
diagnosed instability (``Unstable``). Seeded (derandomized) and bounded, so CI sees the same
examples every time."""
import copy
import math
import tomllib
from importlib import resources
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

import sphflume
from sphflume.engine.watch import Unstable
from sphflume.setup.case import CaseError, case_from_dict
from sphflume.setup.preflight import estimate_particles

FLUME = Path(__file__).parent / "data" / "resume_flume.toml"
#: at most this many particles are run for 10 steps (bigger ones are only checked)
RUN_BELOW = 20_000


def _raw(name: str) -> dict:
    if name == "resume_flume":
        return tomllib.loads(FLUME.read_text())
    raw = tomllib.loads((resources.files("sphflume.cases") / f"{name}.toml").read_text())
    for group in ("resolutions", "schemes", "domains"):  # the variants' tables: mutate the base case
        raw.pop(group, None)
    return raw


BASES = {name: _raw(name) for name in ("resume_flume", "dambreak", "hydrostatic", "hsiao_lin2010")}


def _leaves(node, path=()):
    """Every (path, value) of a raw case: tables' keys and lists' items, at every depth."""
    items = node.items() if isinstance(node, dict) else enumerate(node)
    for k, v in items:
        yield path + (k,), v
        if isinstance(v, (dict, list)):
            yield from _leaves(v, path + (k,))


ODD = [None, True, False, math.nan, math.inf, -math.inf, 0, -1, 1e9, -1e-9, 1e-12,
                       "text", "a,b", "x\ny", "", [], [1.0], [1.0, 2.0, 3.0], [math.nan, 0.0],
       {"x": 1.0}, [[0, 0], [2, 1], [2, 0], [0, 1.5]]]
SCALES = [-1.0, 0.0, 0.5, 0.9, 1.1, 2.0, 10.0, 1e3]


@st.composite
def mutated(draw):
    # choices through a seeded Random, not sampled_from: Hypothesis favours the first elements of
    # a list (its simplest examples), which would fuzz the first keys of the file over and over
    rnd = draw(st.randoms(use_true_random=False))
    name = rnd.choice(sorted(BASES))
    raw = copy.deepcopy(BASES[name])
    for _ in range(rnd.randint(1, 3)):
        leaves = list(_leaves(raw))
        if rnd.random() < 0.5:  # half the time a number: scaled, most such cases still pass check and run
            leaves = [lv for lv in leaves if isinstance(lv[1], (int, float)) and not isinstance(lv[1], bool)] or leaves
        path, value = rnd.choice(leaves)
        parent = raw
        for k in path[:-1]:
            parent = parent[k]
        how = rnd.choice(["scale", "replace", "remove", "add", "scale"])
        if how == "scale" and isinstance(value, (int, float)) and not isinstance(value, bool):
            parent[path[-1]] = value * rnd.choice(SCALES)
        elif how == "remove":
            if isinstance(parent, dict):
                del parent[path[-1]]
            elif len(parent) > 1:
                parent.pop(path[-1])
        elif how == "add" and isinstance(parent, dict):
            parent["unexpected_key"] = copy.deepcopy(rnd.choice(ODD))
        else:
            new = copy.deepcopy(rnd.choice(ODD))  # never the same object twice (no cycles)
            if new is None and isinstance(parent, dict):
                del parent[path[-1]]
            else:
                parent[path[-1]] = new
    return name, raw


@settings(max_examples=100, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.function_scoped_fixture])
@given(mutated())
def test_check_refuses_with_a_case_error_or_the_case_runs(tmp_path_factory, example):
    name, raw = example
    try:
        case = case_from_dict(raw, f"<fuzzed {name}>")
        sphflume.check(case)
    except CaseError as err:
        assert str(err).startswith(f"<fuzzed {name}>")  # it names the file
        event(f"refused: {err.key.split('[')[0].split('.')[0] or 'case'}")
        return
    if sum(estimate_particles(case)) > RUN_BELOW:
        event("accepted, too big to run here")
        return
    out = tmp_path_factory.mktemp("fuzz")
    try:
        res = sphflume.Simulation(case, out_dir=out / "run", write_vtk=False, progress=False).run(max_steps=10)
    except Unstable:
        event("ran: unstable (diagnosed)")
        return  # diagnosed: what the run is for
    assert res.info["status"] in ("paused", "completed")
    event(f"ran: {res.info['status']}")
