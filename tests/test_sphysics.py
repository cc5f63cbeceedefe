"""SPHysics 2D output read back (io.sphysics, replay): PART and DT files written here from the
format's description (SPHysics v2.2 poute_2D.f: seven columns in Fortran 7e16.8, boundary
particles first; DT: a header line, then the time of each PART file) round-trip, and sphflume's
measurements and the thesis' appendix-A extraction on them give the numbers of the run they
were written from."""
import math
from pathlib import Path

import numpy as np
import pytest

import sphflume
from sphflume.io.sphysics import Extraction, SPHysicsError, SPHysicsRun, read_part
from sphflume.replay import sphysics

CASE = Path(__file__).parent / "data" / "resume_flume.toml"


def fortran_e(v: float, w: int = 16, d: int = 8) -> str:
    """A number as Fortran's Ew.d edit descriptor writes it: ±0.ddddddddE±ee, right-aligned."""
    if v == 0.0:
        s = "0." + "0" * d + "E+00"
    else:
        e = math.floor(math.log10(abs(v))) + 1
        m = round(abs(v) / 10.0 ** e, d)
        if m >= 1.0:  # rounding carried into the next decade
            m, e = m / 10.0, e + 1
        s = ("-" if v < 0 else "") + f"{m:.{d}f}" + f"E{e:+03d}"
    return s.rjust(w)


def write_sphysics(folder: Path, frames, nbf: int, nb: int) -> None:
    """A SPHysics 2D run folder: PART_NNNN per frame (x z u w ρ p m), DT, matlabin."""
    folder.mkdir(parents=True, exist_ok=True)
    dt_lines = ["time dt1 dt2 dt_new"]
    for k, (t, cols) in enumerate(frames, start=1):
        rows = zip(*(cols[c] for c in ("x", "z", "u", "w", "rho", "p", "m")))
        (folder / f"PART_{k:04d}").write_text("".join("".join(fortran_e(v) for v in r) + "\n" for r in rows))
        dt_lines.append(f"  {t:.7f}  1.2345E-04  1.2000E-04  1.2500E-04")
    (folder / "DT").write_text("\n".join(dt_lines) + "\n")
    n = frames[0][1]["x"].size
    (folder / "matlabin").write_text(f"{n}\n2.1\n0.0\n0.7\n0.1\n{nb}\n{nbf}\n")


def test_fortran_format_and_reader_round_trip(tmp_path):
    vals = [0.0, 1.0, -1.0, 123.456789, -0.000123456789, 9.999999999, 1e-30, -2.5e7]
    line = "".join(fortran_e(v) for v in vals[:7])
    assert len(line) == 7 * 16 and line.startswith("  0.00000000E+00  0.10000000E+01 -0.10000000E+01")
    (tmp_path / "PART_0001").write_text(line + "\n" + "".join(fortran_e(v) for v in vals[1:]) + "\n")
    a = read_part(tmp_path / "PART_0001")
    got = np.array([a[c] for c in ("x", "z", "u", "w", "rho", "p", "m")]).T
    want = np.array([vals[:7], vals[1:]])
    assert np.allclose(got, want, rtol=5e-8, atol=0)  # eight digits of a mantissa in [0.1, 1): 5e-8 relative


@pytest.fixture(scope="module")
def flume_run(tmp_path_factory):
    """A sphflume run of the test flume (DBC) with frames every 0.1 s, written out again as a
    SPHysics run: boundary particles first (fixed, then the board's), each frame's pressure and
    mass as SPHysics writes them."""
    root = tmp_path_factory.mktemp("sph")
    case = sphflume.load_case(CASE, {"time.end": 0.5, "scheme.boundary": "dbc", "forces.1.extrapolate": False,
                                     "forces.1.offset": 0.06, "forces.1.box": [0.08, 0.0894427191]})
    run = sphflume.Simulation(case, out_dir=root / "ours", progress=False).run()
    frames = []
    for t, _ in run.frames:
        fr = run.frame_near(t)[1]
        kind = fr["type"]
        order = np.concatenate([np.flatnonzero(kind == 1), np.flatnonzero(kind == 2), np.flatnonzero(kind == 0)])
        m = case.fluid.rho0 * case.resolution.dx * case.resolution.spacing_z
        frames.append((t, {"x": fr["points"][order, 0], "z": fr["points"][order, 2],
                           "u": fr["velocity"][order, 0], "w": fr["velocity"][order, 2],
                           "rho": fr["density"][order], "p": fr["pressure"][order],
                           "m": np.full(order.size, m)}))
    nbf, nb = int((frames[0][1]["x"].size and (run.frame(0)["type"] == 1).sum())), int((run.frame(0)["type"] != 0).sum())
    write_sphysics(root / "sph", frames, nbf, nb)
    return case, run, root, frames, nbf, nb


def test_part_files_read_back_as_written(flume_run):
    case, run, root, frames, nbf, nb = flume_run
    sr = SPHysicsRun.open(root / "sph")
    assert (sr.nb, sr.nbf) == (nb, nbf) and np.allclose(sr.times, [t for t, _ in frames], atol=1e-7)
    for (t, want), (t2, got) in zip(frames, sr.frames()):
        for c in want:
            bad = ~np.isclose(got[c], want[c], rtol=5e-8, atol=1e-300)  # half a unit in the 8th digit of a mantissa ≥ 0.1
            assert not bad.any(), (c, got[c][bad][:5], want[c][bad][:5])
    kinds = sr.kinds(frames[0][1]["x"].size)
    assert (kinds[:nbf] == 1).all() and (kinds[nbf:nb] == 2).all() and (kinds[nb:] == 0).all()


def test_the_case_measurements_on_sphysics_frames_match_the_run(flume_run, tmp_path):
    # gauges, pressure probe and the sampling force replayed on the PART files equal the run's
    # own at the frame times, to the eight digits the format keeps (surface 1e-6 m, pressure
    # 0.05 Pa: ρ to 1e-5 kg/m³ times c0² = 300 m²/s² is 3e-3 Pa); frames become sphflume frames
    case, run, root, frames, nbf, nb = flume_run
    rep = sphysics(root / "sph", tmp_path / "rep", case=case)
    assert rep.info["status"] == "completed" and rep.info["frames"] == len(frames)
    assert len(rep.frames) == len(frames)
    times = np.array([t for t, _ in frames])
    for name, tol in (("gauges", 1e-6), ("pressure", 0.05)):
        a, b = run.series(name), rep.series(name)
        for col in a.names:
            ours = np.interp(times, a.t, a[col])
            assert np.allclose(b[col], ours, atol=tol, equal_nan=True), (name, col, b[col], ours)
    fa, fb = run.series("forces"), rep.series("forces")
    for col in ("slope_Fx", "slope_Fz"):
        assert np.allclose(fb[col], np.interp(times, fa.t, fa[col]), atol=0.01), col


def test_appendix_a_extraction_equals_the_declared_sampling_probe(flume_run, tmp_path):
    # the A.2 (sloping wall) input on the 1:2 beach, origin at its toe: one column of ten areas
    # 0.08 m across, centred 0.06 m off the slope, over its 0.894 m; the same boxes as the
    # case's "slope" sampling probe (offset 0.06, box 0.08 × L/10, no extrapolation), whose
    # force is Σ p̄ Δs along −n: the extraction's means give the same force
    case, run, root, frames, nbf, nb = flume_run
    L = math.hypot(0.8, 0.4)
    angle = math.degrees(math.atan2(0.4, 0.8))
    n_all = frames[0][1]["x"].size
    inp = tmp_path / "extract.txt"
    inp.write_text(f"{len(frames)}\n{n_all}\n{nb}\n1\nCX\n0.0\n0.06\n0.0\n{L}\n0.08\n{L / 10}\n"
                   f"{angle}\n1.2\n0.0\nPRESSURE\n")
    rep = sphysics(root / "sph", tmp_path / "ex", case=case, extract=inp)
    ex = rep.series("extract_Cx=0.06")
    assert ex is not None and len(ex.names) == 10 and len(ex.t) == len(frames)
    means = np.nan_to_num(np.array([ex[c] for c in ex.names]).T, nan=0.0)
    F = means.sum(axis=1) * (L / 10)
    s, c = math.sin(math.radians(angle)), math.cos(math.radians(angle))
    fr = rep.series("forces")
    assert np.allclose(fr["slope_Fx"], F * s, atol=0.01) and np.allclose(fr["slope_Fz"], -F * c, atol=0.01)
    assert np.abs(F).max() > 10.0  # the beach is under water: a real force, not zeros


def test_bad_sphysics_input_is_refused_with_file_and_reason(flume_run, tmp_path):
    case, run, root, frames, nbf, nb = flume_run
    bad = tmp_path / "bad"
    write_sphysics(bad, frames[:2], nbf, nb)
    (bad / "PART_0002").write_text((bad / "PART_0002").read_text().replace("E", "X", 1))
    with pytest.raises(SPHysicsError, match=r"PART_0002: line 1: not numbers"):
        list(SPHysicsRun.open(bad).frames())
    (bad / "PART_0002").rename(bad / "PART_0003")
    with pytest.raises(SPHysicsError, match=r"PART_0002: missing: the PART files must run"):
        SPHysicsRun.open(bad)
    (bad / "PART_0003").unlink()
    (bad / "matlabin").unlink()
    with pytest.raises(SPHysicsError, match=r"matlabin: missing: give the number of boundary particles"):
        SPHysicsRun.open(bad)
    (bad / "DT").unlink()
    with pytest.raises(SPHysicsError, match=r"DT: missing"):
        SPHysicsRun.open(bad, nb=nb)
    inp = tmp_path / "x.txt"
    inp.write_text("3 100 10 1 CY 0.1 0.5 0 0.3 0.02 0.02 PRESSURE")
    with pytest.raises(SPHysicsError, match=r"direction: 'CY'"):
        Extraction.read(inp)
    inp.write_text("3 100 10 1 CX 0.1 0.5 0 0.3 0.02 0.02 DENSITY")
    with pytest.raises(SPHysicsError, match=r"property: 'DENSITY'"):
        Extraction.read(inp)


def test_a_case_with_another_speed_of_sound_is_refused_with_the_one_that_fits(flume_run, tmp_path):
    # the frames' pressures are the equation of state of their densities at the run's c0
    # (10·√(g·0.3) = 17.16 m/s); a case at 12·√(g·0.3) would measure other pressures: refused,
    # naming the c0 the file's pressures fit
    from sphflume.setup.case import CaseError
    case, run, root, frames, nbf, nb = flume_run
    other = sphflume.load_case(CASE, {"time.end": 0.5, "scheme.boundary": "dbc", "eos.coef_sound": 12.0})
    c0 = 10.0 * math.sqrt(9.81 * 0.3)
    with pytest.raises(CaseError, match=rf"eos: .*fit c0 = {c0:.4g} m/s.*set eos.c0 = {c0:.4g}"):
        sphysics(root / "sph", tmp_path / "c0", case=other)
