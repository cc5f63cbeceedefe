"""Every bad input refused before the run, in one line naming the file, the key and the reason
(issue 12's list, table-driven), by `check` and `run` alike; and `report` on a folder it cannot
read. None of them may reach a traceback."""
import json
import math
import os
from pathlib import Path

import pytest

import sphflume
from sphflume.cli import main
from sphflume.setup.case import CaseError

NAN, INF = math.nan, math.inf
FLUME = Path(__file__).parent / "data" / "resume_flume.toml"

# (case, overrides, the key the error must name, a fragment of the reason)
MUTATIONS = [
    ("hsiao_lin2010", {"fluid_regions.0.level": NAN}, "fluid_regions[0].level", "finite"),
    ("hsiao_lin2010", {"fluid_regions.0.level": INF}, "fluid_regions[0].level", "finite"),
    ("hsiao_lin2010", {"fluid_regions.0.level": -1.0}, "fluid_regions[0]", "outside the domain"),
    ("hsiao_lin2010", {"resolution.anchor": [NAN, 0.0]}, "resolution.anchor[0]", "finite"),
    ("hsiao_lin2010", {"resolution.anchor": [0.0, -INF]}, "resolution.anchor[1]", "finite"),
    ("hsiao_lin2010", {"time.end": INF}, "time.end", "finite"),
    ("hsiao_lin2010", {"time.end": "inf"}, "time.end", "finite"),
    ("hsiao_lin2010", {"fluid.rho0": INF}, "fluid.rho0", "finite"),
    ("hsiao_lin2010", {"fluid.gravity": INF}, "fluid.gravity", "finite"),
    ("dambreak", {"eos.c0": INF}, "eos.c0", "finite"),
    ("hsiao_lin2010", {"eos.coef_sound": INF}, "eos.coef_sound", "finite"),
    ("hsiao_lin2010", {"eos.coef_sound": True}, "eos.coef_sound", "boolean"),
    ("hsiao_lin2010", {"scheme.cfl": True}, "scheme.cfl", "boolean"),
    ("hsiao_lin2010", {"domain.x": [0.0, True]}, "domain.x", "boolean"),
    ("hsiao_lin2010", {"scheme.verlet_euler_every": False}, "scheme.verlet_euler_every", "boolean"),
    ("hsiao_lin2010", {"gauges.0.name": "WG,1"}, "gauges[0].name", "safe column name"),
    ("hsiao_lin2010", {"gauges.0.name": "WG\n1"}, "gauges[0].name", "safe column name"),
    ("hsiao_lin2010", {"forces.0.name": "a b"}, "forces[0].name", "safe column name"),
    ("hsiao_lin2010", {"pressure_probes": [{"name": "in_beach", "x": 14.0, "z": 0.05}]},
     "pressure_probes[0]", "inside solids"),
    ("dambreak", {"fluid_regions": [{"type": "polygon", "points": [[0, 0], [2, 1], [2, 0], [0, 1.5]]}]},
     "fluid_regions[0].points", "crosses itself"),
    ("dambreak", {"solids": [{"type": "tank", "x": [0.0, 4.0], "z": [0.0, 3.0]},
                             {"type": "box", "x": [10.0, 11.0], "z": [0.0, 1.0]}]},
     "solids[1]", "wholly outside the domain"),
    ("hsiao_lin2010", {"wavemakers.0.x": 1.0e6}, "wavemakers[0]", "outside the domain"),
    ("hsiao_lin2010", {"wavemakers.0.wave_height": 0.17},
     "wavemakers[0]", "wave_height/depth"),
    ("hsiao_lin2010", {"resolution.dx": 1.0e-5}, "resolution.dx", "GiB"),
    # a domain far larger than its water: the neighbour grid, not the particles, would not fit
    # (found by the fuzz test: it died allocating 11.6 TiB of grid for 6,518 particles)
    ("hsiao_lin2010", {"domain.x": [0.0, 1.0e9]}, "domain", "neighbour grid"),
    ("hsiao_lin2010", {"output.folder": ""}, "output.folder", "at least 1 character"),
]


@pytest.mark.parametrize("name, overrides, key, reason", MUTATIONS,
                         ids=[f"{k}={o[next(iter(o))]!r}"[:40] for _, o, k, _ in MUTATIONS])
def test_each_bad_input_is_one_case_error_naming_the_key(name, overrides, key, reason):
    with pytest.raises(CaseError) as err:
        sphflume.check(sphflume.load_case(name, overrides))
    assert err.value.key == key
    assert reason in err.value.reason
    assert "\n" not in str(err.value).replace("'WG\\n1'", "")  # one line (the name quoted as repr)


def _one_line_error(capsys, argv, *fragments, code=2):
    assert main([str(a) for a in argv]) == code
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err and "Traceback" not in err, err
    for f in fragments:
        assert f in err, err
    return err


def _motion(tmp_path, body: bytes | str) -> Path:
    """A copy of the flume case whose piston follows the motion file ``body``."""
    m = tmp_path / "motion.txt"
    m.write_bytes(body if isinstance(body, bytes) else body.encode())
    regular = 'type = "regular_piston"\nx = 0.0\nz = [0.0, 0.6]\nwave_height = 0.08\nperiod = 1.0\ndepth = 0.3\nramp = 0.5\n'
    assert regular in FLUME.read_text()
    text = FLUME.read_text().replace(regular, 'type = "file_piston"\nx = 0.0\nz = [0.0, 0.6]\nfile = "motion.txt"\n')
    case = tmp_path / "case.toml"
    case.write_text(text)
    return case


@pytest.mark.parametrize("body, reason", [
    (None, "no such motion file"),
    ("0 0\n1 nan\n", "non-finite"),
    ("0 0\n1 0.01\n0.5 0.02\n", "time must increase"),
    (b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe", "not a text file"),
    ("0 0\n1 100\n", "outside the domain"),
], ids=["missing", "nan", "not-monotonic", "binary", "driven-away"])
def test_check_reads_the_motion_file(tmp_path, capsys, body, reason):
    case = _motion(tmp_path, body if body is not None else "")
    if body is None:
        (tmp_path / "motion.txt").unlink()
    _one_line_error(capsys, ["check", case], "wavemakers[0]", reason)
    _one_line_error(capsys, ["run", case, "--out", tmp_path / "out"], "wavemakers[0]", reason)
    assert not (tmp_path / "out").exists()  # refused before the folder is made


def test_bad_end_times_and_output_folders_are_refused(tmp_path, capsys):
    _one_line_error(capsys, ["run", FLUME, "--end-time", "inf"], "--end-time", "finite")
    _one_line_error(capsys, ["run", FLUME, "--end-time", "nan"], "--end-time", "finite")
    _one_line_error(capsys, ["run", FLUME, "--out", ""], "--out", "empty path")
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    _one_line_error(capsys, ["run", FLUME, "--out", a_file], str(a_file), "is a file")
    _one_line_error(capsys, ["run", FLUME, "--out", a_file / "sub"], "is a file, not a folder")
    _one_line_error(capsys, ["run", FLUME, "--out", tmp_path / ("x" * 300)], "too long")
    if os.geteuid() != 0:  # root may write anywhere
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        _one_line_error(capsys, ["run", FLUME, "--out", locked / "out"], "permission denied")
    _one_line_error(capsys, ["run", FLUME, "--set", "fluid_regions.0.level=nan"], "fluid_regions[0].level", "finite")


@pytest.fixture(scope="module")
def hsiao_run(tmp_path_factory):
    """A tenth of a second of Hsiao & Lin (short domain, preview): a run folder for `report`."""
    out = tmp_path_factory.mktemp("hl") / "run"
    case = sphflume.load_case("hsiao_lin2010", variants={"domains": "short"})
    sphflume.Simulation(case, out_dir=out, end_time=0.1, progress=False).run()
    return out


def _copy(src: Path, dst: Path) -> Path:
    import shutil
    shutil.copytree(src, dst)
    return dst


def test_report_on_folders_it_cannot_read(tmp_path, capsys, hsiao_run):
    _one_line_error(capsys, ["report", "hsiao_lin2010", tmp_path], "run.json", "missing")
    _one_line_error(capsys, ["report", "ramsden1993", hsiao_run], "a run of case 'hsiao_lin2010'")
    cut = _copy(hsiao_run, tmp_path / "cut_json")
    text = (cut / "run.json").read_text()
    (cut / "run.json").write_text(text[: len(text) // 2])
    _one_line_error(capsys, ["report", "hsiao_lin2010", cut], "run.json", "damaged or cut short")
    cut = _copy(hsiao_run, tmp_path / "cut_csv")
    text = (cut / "gauges.csv").read_text()
    (cut / "gauges.csv").write_text(text[: len(text) - 9])  # the last row loses its last columns
    _one_line_error(capsys, ["report", "hsiao_lin2010", cut], "gauges.csv")
    gone = _copy(hsiao_run, tmp_path / "no_forces")
    (gone / "forces.csv").unlink()
    _one_line_error(capsys, ["report", "hsiao_lin2010", gone], "forces.csv", "missing")
    frame = _copy(hsiao_run, tmp_path / "no_frame")
    (frame / "particles_0000.vtu").unlink()
    _one_line_error(capsys, ["report", "hsiao_lin2010", frame], "particles_0000.vtu", "missing")
    frame = _copy(hsiao_run, tmp_path / "cut_frame")
    raw = (frame / "particles_0000.vtu").read_bytes()
    (frame / "particles_0000.vtu").write_bytes(raw[: len(raw) // 2])
    _one_line_error(capsys, ["report", "hsiao_lin2010", frame], "particles_0000.vtu", "damaged or cut short")


def test_report_says_when_the_run_did_not_complete(tmp_path, capsys, hsiao_run):
    stopped = _copy(hsiao_run, tmp_path / "stopped")
    info = json.loads((stopped / "run.json").read_text())
    info.update(status="interrupted", diagnosis="stopped by SIGTERM at t = 0.1 s")
    (stopped / "run.json").write_text(json.dumps(info))
    assert main(["report", "hsiao_lin2010", str(stopped)]) == 0
    assert "the run is interrupted" in capsys.readouterr().err
    assert "This run did not complete: interrupted" in (stopped / "report" / "report.md").read_text()
