"""Runs that survive: checkpoint and resume (bit for bit), signals, output folders that are not
mixed. The case (tests/data/resume_flume.toml) is a small flume with every kind of measurement,
so every measurement's state and file goes through the checkpoint."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import sphflume
from sphflume.cli import main
from sphflume.io.checkpoint import CheckpointError, read_checkpoint
from sphflume.io.folder import RunFolder, RunFolderError

CASE = Path(__file__).parent / "data" / "resume_flume.toml"
OUTPUT = (".csv", ".vtu", ".pvd")


def same_files(a: Path, b: Path) -> list[str]:
    """Names of the output files (CSV, frames, collection) of two run folders; asserts that
    both have the same ones and that each pair is identical byte for byte."""
    names = sorted(f.name for f in a.iterdir() if f.suffix in OUTPUT)
    assert names == sorted(f.name for f in b.iterdir() if f.suffix in OUTPUT)
    for n in names:
        assert (a / n).read_bytes() == (b / n).read_bytes(), f"{n} differs"
    return names


def same_state(a: Path, b: Path) -> None:
    """The final checkpoints hold identical arrays: every particle field, in the same order."""
    A, ma = read_checkpoint(a)
    B, mb = read_checkpoint(b)
    assert sorted(A) == sorted(B)
    for k in A:
        assert np.array_equal(A[k], B[k]), f"array {k} differs"
    assert ma["driver"] == mb["driver"] and ma["model"] == mb["model"]


@pytest.mark.parametrize("scheme", [{}, {"scheme.integrator": "verlet", "scheme.boundary": "dbc"},
                                    {"scheme.wall_friction": "laminar"}],
                         ids=["symplectic-mdbc", "verlet-dbc", "mdbc-laminar-layer"])
def test_paused_and_resumed_run_equals_an_uninterrupted_one_bit_for_bit(tmp_path, scheme):
    # paused twice at arbitrary steps (the Verlet chain's Euler count, a frame, the overtopping
    # record's history and the laminar wall layer's memories all cross a checkpoint), resumed each time
    case = sphflume.load_case(CASE, {**scheme, "time.end": 0.6})
    whole = sphflume.Simulation(case, out_dir=tmp_path / "whole", progress=False).run()
    assert whole.info["status"] == "completed"
    r = sphflume.Simulation(case, out_dir=tmp_path / "parts", progress=False).run(max_steps=137)
    assert r.info["status"] == "paused" and r.info["steps"] == 137
    r = sphflume.Simulation.resume(tmp_path / "parts", progress=False).run(max_steps=301)
    assert r.info["status"] == "paused" and r.info["steps"] == 438
    r = sphflume.Simulation.resume(tmp_path / "parts", progress=False).run()
    assert r.info["status"] == "completed" and r.info["steps"] == whole.info["steps"]
    assert [s["steps"] for s in r.info["sittings"]] == [137, 301, whole.info["steps"] - 438]
    names = same_files(tmp_path / "whole", tmp_path / "parts")
    assert {"gauges.csv", "pressure.csv", "forces.csv", "velocity.csv", "overtopping.csv", "runup.csv",
            "wavemakers.csv", "particles_0006.vtu"} <= set(names)
    same_state(tmp_path / "whole", tmp_path / "parts")
    # the series continue: no gap and no duplicated row
    t = r.series("gauges").t
    np.testing.assert_allclose(np.diff(t), 0.02, atol=2e-6)


def test_a_finished_run_can_be_extended(tmp_path):
    case = sphflume.load_case(CASE, {"time.end": 0.2})
    sphflume.Simulation(case, out_dir=tmp_path / "a", progress=False).run()
    with pytest.raises(CheckpointError, match="already reached t = 0.2 s"):
        sphflume.Simulation.resume(tmp_path / "a")
    r = sphflume.Simulation.resume(tmp_path / "a", end_time=0.3, progress=False).run()
    assert r.info["status"] == "completed" and r.info["t_end"] == 0.3
    t = r.series("gauges").t
    assert t[-1] == pytest.approx(0.3) and np.all(np.diff(t) > 0.019)


def _cli(*args, env=None, **kw):
    return subprocess.Popen([sys.executable, "-m", "sphflume.cli", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env={**os.environ, **(env or {})}, **kw)


def _wait_for(cond, timeout=120.0, proc=None):
    t0 = time.time()
    while not cond():
        if proc is not None and proc.poll() is not None:
            raise AssertionError(f"the run ended first: {proc.communicate()}")
        if time.time() - t0 > timeout:
            raise AssertionError("timed out")
        time.sleep(0.05)


def _checkpoint_t(folder: Path) -> float:
    try:
        return read_checkpoint(folder)[1]["driver"]["t"]
    except Exception:
        return 0.0


@pytest.mark.slow
def test_kill_9_mid_run_then_resume_equals_an_uninterrupted_run(tmp_path):
    """kill -9 (no handler can run) after a checkpoint: `sphflume resume` continues from it
    and ends with the uninterrupted run's files and state, bit for bit (one thread each)."""
    common = ["--threads", "1", "--end-time", "2.0", "--set", "output.checkpoint_interval=0.3"]
    ref = _cli("run", CASE, "--out", tmp_path / "ref", *common)
    proc = _cli("run", CASE, "--out", tmp_path / "killed", *common)
    _wait_for(lambda: _checkpoint_t(tmp_path / "killed") > 0.4, proc=proc)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    info = json.loads((tmp_path / "killed" / "run.json").read_text())
    assert info["status"] == "running"  # what kill -9 leaves: the record of the last checkpoint
    assert ref.wait() == 0, ref.communicate()
    res = _cli("resume", tmp_path / "killed")
    out, err = res.communicate()
    assert res.returncode == 0, err
    assert "resumed at t = " in out
    same_files(tmp_path / "ref", tmp_path / "killed")
    same_state(tmp_path / "ref", tmp_path / "killed")


@pytest.mark.slow
def test_sigterm_during_compilation_ends_cleanly(tmp_path):
    # an empty Numba cache: the loops compile for tens of seconds after the folder is claimed
    out = tmp_path / "run"
    proc = _cli("run", CASE, "--out", out, env={"NUMBA_CACHE_DIR": str(tmp_path / "cache")})
    _wait_for(lambda: (out / "run.json").is_file(), proc=proc)
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 143, stderr
    assert "Traceback" not in stderr
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "interrupted" and "while setting up (compiling)" in info["diagnosis"]
    assert info["details"]["signal"] == "SIGTERM"


@pytest.mark.slow
@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_while_stepping_checkpoints_and_the_run_resumes(tmp_path, sig, code):
    out = tmp_path / "run"
    proc = _cli("run", CASE, "--out", out, "--end-time", "3.0", "--threads", "1")
    _wait_for(lambda: (out / "gauges.csv").is_file() and (out / "gauges.csv").read_text().count("\n") > 20,
              proc=proc)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == code, stderr
    assert "Traceback" not in stderr and "sphflume resume" in stderr
    info = json.loads((out / "run.json").read_text())
    assert info["status"] == "interrupted" and info["details"]["signal"] == signal.Signals(sig).name
    text = (out / "gauges.csv").read_text()
    assert text.endswith("\n") and len({len(row.split(",")) for row in text.splitlines()}) == 1
    t_stop = info["t_end"]
    assert _checkpoint_t(out) == t_stop  # checkpointed where it stopped: nothing is lost
    res = _cli("resume", out)
    res.communicate()
    assert res.returncode == 0
    t = sphflume.read_results(out).series("gauges").t
    np.testing.assert_allclose(np.diff(t), 0.02, atol=2e-6)
    assert t[-1] == pytest.approx(3.0)


def test_a_used_folder_is_refused_unless_overwritten(tmp_path, capsys):
    out = tmp_path / "run"
    args = ["run", str(CASE), "--out", str(out), "--end-time", "0.05"]
    assert main(args) == 0
    capsys.readouterr()
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "holds another run" in err and "--overwrite" in err
    assert "\n" not in err
    (out / "gauges.csv").write_text("t,G1\n")  # the old run's file is cleared, not mixed
    assert main(args + ["--overwrite"]) == 0
    assert sphflume.read_results(out).series("gauges").t.size == 3
    # a folder of someone else's files is never cleared
    other = tmp_path / "mine"
    other.mkdir()
    (other / "thesis.docx").write_text("x")
    assert main(["run", str(CASE), "--out", str(other), "--end-time", "0.05", "--overwrite"]) == 2
    assert "holds no run" in capsys.readouterr().err and (other / "thesis.docx").exists()


def test_two_runs_cannot_share_a_folder(tmp_path):
    held = RunFolder(tmp_path / "run")
    held.claim("new")
    try:
        with pytest.raises(RunFolderError, match=rf"another run \(pid {os.getpid()}\) is writing"):
            RunFolder(tmp_path / "run").claim("overwrite")
    finally:
        held.release()
    RunFolder(tmp_path / "run").claim("new")  # released: free again (only the lock file is there)


def test_resume_of_a_folder_whose_file_was_cut_is_one_line(tmp_path, capsys):
    case = sphflume.load_case(CASE, {"time.end": 0.2})
    sphflume.Simulation(case, out_dir=tmp_path / "run", progress=False).run(max_steps=60)
    (tmp_path / "run" / "gauges.csv").write_text("t,G1,G2\n")  # rows lost since the checkpoint
    assert main(["resume", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err
    assert "gauges.csv" in err and "shorter than at the checkpoint" in err
    assert json.loads((tmp_path / "run" / "run.json").read_text())["status"] == "failed"


def test_a_signal_swallowed_by_a_compiler_callback_still_stops_the_run(capfd):
    # the signal handler raises Interrupted at once while setting up; if it lands inside a ctypes
    # callback (llvmlite's object-cache notice during compilation), Python ignores the
    # exception. It is then re-raised once setting up ends (raise_missed), with no traceback
    # printed on the way (seen once in the suite: the run completed with exit 0 instead of 143)
    import ctypes
    from sphflume.simulation import Interrupted, _StopRequests
    with _StopRequests() as stop:
        cb = ctypes.CFUNCTYPE(None)(lambda: stop._handler(signal.SIGTERM, None))
        cb()  # the exception dies in the callback
        with pytest.raises(Interrupted) as err:
            stop.raise_missed()
    assert err.value.signum == signal.SIGTERM
    assert "Traceback" not in capfd.readouterr().err


_HALF_BUILT = """
import gc, signal
from llvmlite.binding import ffi
from sphflume.simulation import Interrupted, _StopRequests

class Cut(ffi.ObjectRef):
    def __init__(self):
        signal.raise_signal(signal.SIGTERM)  # the handler raises here, before the pointer is set
        super().__init__(None)

kept = []
with _StopRequests():
    for k in range(2):
        try:
            Cut()
        except Interrupted as err:
            kept.append(err)  # its traceback keeps the half-built object alive
    kept.pop(0)  # one is collected while setting up ends,
    gc.collect()
kept.clear()  # the other after it
gc.collect()
print("collected")
"""


def test_a_signal_that_cuts_an_llvmlite_object_in_half_prints_no_traceback():
    # CI, 2026-12-24: SIGTERM while compiling landed in llvmlite's PassBuilder.__init__; the
    # half-built object's finalizer failed later ("Exception ignored in ObjectRef.__del__ ...
    # AttributeError: _as_parameter_"), a traceback on stderr of a run that stopped cleanly
    proc = subprocess.run([sys.executable, "-c", _HALF_BUILT], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "collected" in proc.stdout, proc.stderr
    assert "Traceback" not in proc.stderr, proc.stderr


def test_a_checkpoint_that_does_not_fit_the_build_is_refused_in_one_line(tmp_path, capsys):
    # a checkpoint written before the case's build changed (2026-12-24: unreachable boundary
    # bands no longer built) used to pass the case check and fail inside the run, a traceback
    # that also marked the run 'failed'. Here the checkpoint loses one particle, as an older build's
    # count differs from today's.
    case = sphflume.load_case(CASE, {"time.end": 0.2})
    sphflume.Simulation(case, out_dir=tmp_path / "run", progress=False).run(max_steps=40)
    path = tmp_path / "run" / "checkpoint.npz"
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    n = arrays["kind"].size
    for k, v in arrays.items():
        if k != "__meta__" and v.shape[-1:] == (n,):
            arrays[k] = v[..., :-1]
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)
    before = (tmp_path / "run" / "run.json").read_text()
    assert main(["resume", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err
    assert "checkpoint.npz" in err and "checkpoint array 'f'" in err
    assert f"builds it has {n:,} particles, the checkpoint {n - 1:,}" in err
    assert (tmp_path / "run" / "run.json").read_text() == before  # the run's record is left as it was


def test_a_resume_can_change_the_cfl_number_and_nothing_else(tmp_path, capsys):
    # a wave's approach at ζ = 0.4, its impact at the case's ζ = 0.2 (validation/RESULTS.md,
    # the thirty-first session's section): the changed ζ must hold from the checkpoint on, be
    # recorded in run.json and the report's run line, and leave the flow the same
    import shutil
    from sphflume.experiments.common import run_line
    from sphflume.io.results import Run
    from sphflume.setup.case import CaseError
    case = sphflume.load_case(CASE, {"time.end": 0.2, "scheme.cfl": 0.4})
    sphflume.Simulation(case, out_dir=tmp_path / "a", progress=False).run()
    shutil.copytree(tmp_path / "a", tmp_path / "b")
    a = sphflume.Simulation.resume(tmp_path / "a", end_time=0.4, progress=False).run()
    b = sphflume.Simulation.resume(tmp_path / "b", end_time=0.4, progress=False, changes={"scheme.cfl": 0.2}).run()
    assert b.info["status"] == "completed" and b.info["case"]["scheme"]["cfl"] == 0.2
    assert "changed" not in b.info["sittings"][0]
    assert b.info["sittings"][1]["changed"] == {"scheme.cfl": [0.4, 0.2]}
    assert "scheme.cfl 0.4 until t = 0.2 s, 0.2 from then on" in run_line(Run(tmp_path / "b"))
    # Δt = ζ·min(Δt_f, Δt_cv) (eq 3-23): half the ζ, twice the steps, less the steps that land
    # on an instant (10 gauge instants and 2 frames in the 0.2 s: measured 300 against 160)
    na, nb = a.info["sittings"][1]["steps"], b.info["sittings"][1]["steps"]
    assert 1.75 < nb / na < 2.05, (na, nb)
    # the flow is ζ's to halve: the gauges of the two agree to a small fraction of the wave
    ga, gb = a.series("gauges"), b.series("gauges")
    assert np.array_equal(ga.t, gb.t)
    diff = max(np.max(np.abs(ga[c] - gb[c])) for c in ga.names)
    # [m]: measured 2e-6 (the CSV's last digit) against the 4.2 mm the wave moves G1 by
    assert diff < 5e-5, diff
    # what the state depends on cannot change, and a bad value is refused as a case file's is
    with pytest.raises(CaseError, match=r"--set: resolution.dx: cannot change at a resume"):
        sphflume.Simulation.resume(tmp_path / "a", end_time=0.6, changes={"resolution.dx": 0.02})
    with pytest.raises(CaseError, match=r"--set: scheme.cfl: .*less than or equal to 1"):
        sphflume.Simulation.resume(tmp_path / "a", end_time=0.6, changes={"scheme.cfl": 1.5})
    before = (tmp_path / "a" / "run.json").read_text()
    assert main(["resume", str(tmp_path / "a"), "--end-time", "0.6", "--set", "eos.coef_sound=20"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: --set: eos.coef_sound: cannot change") and "\n" not in err
    assert (tmp_path / "a" / "run.json").read_text() == before
