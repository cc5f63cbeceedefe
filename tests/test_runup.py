"""Runup gauges (measure.runup): the wet-run rule on made-up particles, the case checks, and a
solitary wave's runup on a plane slope against Synolakis (1987)."""
import numpy as np
import pytest

import sphflume
from sphflume.measure.runup import chain_abscissae, highest_on, wet_run
from sphflume.setup.case import CaseError
from sphflume.setup.faces import check_faces, runup_chain


def test_wet_run_stops_at_the_first_gap_longer_than_allowed():
    s = np.array([0.0, 0.01, 0.02, 0.035, 0.05, 0.2, 0.21])  # a drop thrown 0.15 ahead of the tongue
    assert wet_run(s, 0.02) == (0.0, 0.05)
    assert wet_run(s, 0.2) == (0.0, 0.21)
    assert np.isnan(wet_run(np.zeros(0), 0.02)[0])


def test_runup_chain_over_a_seawall_reads_its_crest_and_its_tip():
    """Water up the Hsiao & Lin seawall's front, over the crest and 2 cm down the back: the tip is
    on the back face, the highest wet point is the crest (0.256 m)."""
    case = sphflume.load_case("hsiao_lin2010")
    k = [g.name for g in case.runup].index("seawall")
    chain = runup_chain(case, k)
    assert chain[0].a == pytest.approx((13.6, 0.18)) and chain[1].a == pytest.approx(chain[0].b)
    assert chain[2].b[1] < chain[2].a[1]                   # the back face runs down
    L = [f.length for f in chain]
    s = np.arange(0.0, L[0] + L[1] + 0.02, 0.004)           # wet points every 4 mm
    x, z = [], []
    for sv in s:                                            # 5 mm in front of the chain
        acc = 0.0
        for f in chain:
            if sv <= acc + f.length:
                px, pz = f.point_at(sv - acc)
                x.append(px + 0.005 * f.n[0])
                z.append(pz + 0.005 * f.n[1])
                break
            acc += f.length
    got = chain_abscissae(chain, np.array(x), np.array(z), 0.01, 0.01)
    s0, s1 = wet_run(got, 0.01)
    assert s0 <= 0.004 + 1e-9 and s1 == pytest.approx(s[-1], abs=0.005)  # s = 0 itself may round off the face
    assert highest_on(chain, s0, s1) == pytest.approx(0.256)


def test_runup_faces_must_exist_and_join():
    with pytest.raises(CaseError, match=r"runup\[0\].faces\[1\].*does not start where"):
        check_faces(sphflume.load_case("hsiao_lin2010", {"runup": [{"name": "r", "solid": 0,
                                                                      "faces": ["front", "back"]}]}))
    with pytest.raises(CaseError, match=r"runup\[0\].faces\[0\].*no face 'side'"):
        check_faces(sphflume.load_case("hsiao_lin2010", {"runup": [{"name": "r", "solid": 0, "faces": ["side"]}]}))


@pytest.mark.slow
def test_solitary_wave_runup_on_a_plane_slope_matches_synolakis(tmp_out):
    """H/d = 0.2 on a 1:2 slope (non-breaking: H/d < 0.818 (cot β)^(−10/9) = 0.378), d = 0.2 m,
    mDBC free-slip walls (the built-in case solitary_runup, here at 16 particles over the depth
    and to 4.4 s, half a second past the top of the runup at 3.85 s, to keep the suite short):
    R/d = 2.831 √(cot β) (H/d)^1.25 = 0.536, R = 0.107 m; measured 0.1000 m (−6.6 %) on 2
    cores (the case's own 20 particles: 0.102 m, −4.7 %). Tolerance 10 % (the issue's): the law
    is first order in the wave's nonlinearity (Li & Raichlen's second-order term adds +4 % here)
    and the wet tip is read to about a particle spacing along the slope (the still shoreline
    reads 7 mm low: its top particle sits half a spacing under the level)."""
    case = sphflume.load_case("solitary_runup", {"resolution.dx": 0.0125, "time.end": 4.4})
    res = sphflume.Simulation(case, out_dir=tmp_out, write_vtk=False, progress=False).run()
    r = res.series("runup")
    d, H, cot = 0.2, 0.04, 2.0
    R = np.nanmax(r["slope_z"]) - d
    law = d * 2.831 * np.sqrt(cot) * (H / d) ** 1.25
    assert R == pytest.approx(law, rel=0.10), f"R = {R:.4f} m, Synolakis {law:.4f} m"
    # the tip comes back down: the record holds the whole runup, not a level set at the start
    assert r["slope_z"][-1] - d < 0.6 * R
