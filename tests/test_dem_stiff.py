"""The stiff and extreme DEM suite (config/suites/dem-stiff.yaml) without LAMMPS: the decks
adapt their time step to k_n and their per-pair damping to the restitution. The runs
themselves are the accuracy target's (workflow/rules/accuracy.smk)."""

import json
import math
import re
from pathlib import Path

import pytest

import lammps_inputs as li
from scene import read_scene_file

ROOT = Path(__file__).resolve().parents[1]
SUITE = ROOT / "config" / "suites" / "dem-stiff.yaml"


@pytest.fixture(scope="module")
def decks(tmp_path_factory):
    out = {}
    for sc in read_scene_file(SUITE):
        sc = sc.at_variant("small")
        work = tmp_path_factory.mktemp(sc.name)
        info = li.build_deck(sc, 1, work)
        out[sc.name.removeprefix("dem-stiff-")] = (sc, info, json.loads((work / "dem.json").read_text()),
                                                   (work / "in.contact").read_text())
    return out


def test_time_step_adapts_to_the_stiffness(decks):
    _, ref, ref_meta, _ = decks["reference"]
    _, stiff, stiff_meta, contact = decks["kn2e6"]
    # t_c ~ 1/sqrt(k_n): ten times stiffer, sqrt(10) shorter collisions and steps
    assert stiff.collision_time / ref.collision_time == pytest.approx(1 / math.sqrt(10), rel=1e-12)
    assert stiff_meta["dt"] / ref_meta["dt"] == pytest.approx(1 / math.sqrt(10), rel=0.01)
    assert stiff_meta["dt"] <= stiff.collision_time / 50 and 1 / stiff_meta["dt"] == pytest.approx(round(1 / stiff_meta["dt"]))
    assert float(re.search(r"^timestep\s+(\S+)", contact, re.M).group(1)) == pytest.approx(stiff_meta["dt"], rel=1e-10)
    # the same simulated time takes sqrt(10) times the steps
    assert stiff_meta["end_step"] / ref_meta["end_step"] == pytest.approx(math.sqrt(10), rel=0.01)


@pytest.mark.parametrize("case, e", [("e0.5", 0.5), ("e0.99", 0.99), ("reference", 0.88)])
def test_damping_of_every_pair_gives_the_restitution(decks, case, e):
    sc, info, meta, contact = decks[case]
    zeta = li.damping_ratio(e)
    assert math.exp(-math.pi * zeta / math.sqrt(1 - zeta ** 2)) == pytest.approx(e, rel=1e-12)
    lines = re.findall(r"^pair_coeff (\d+) (\d+) hooke (\S+) (\S+)", contact, re.M)
    assert len(lines) == len(info.pairs) == 6           # L-L, L-S, S-S, 2 with the base, base-base
    for (i, j, kn, damp), pair in zip(lines, info.pairs):
        assert (int(i), int(j)) == (pair.i, pair.j) and float(kn) == pytest.approx(sc.dem["contact"]["kn"])
        assert float(damp) == pytest.approx(2 * zeta * math.sqrt(float(kn) / pair.m_eff), rel=1e-9)
    # heavier damping lengthens the collision, t_c = pi / (omega0 sqrt(1 - zeta^2))
    small = min(info.pairs, key=lambda p: p.m_eff)
    assert info.collision_time == pytest.approx(math.pi / math.sqrt(sc.dem["contact"]["kn"] / small.m_eff) / math.sqrt(1 - zeta ** 2))


@pytest.mark.lammps
@pytest.mark.parametrize("case, e", [("kn2e6", 0.88), ("e0.5", 0.5), ("e0.99", 0.99)])
def test_head_on_collisions_in_lammps_give_the_restitution(decks, tmp_path, case, e):
    # two-sphere collisions, one per type pair (with the frozen base too); 50 steps per collision
    # resolve the strongly damped one to 1.5 %
    measured = li.measure_restitution(decks[case][0], tmp_path)
    assert len(measured) == 5
    for pair, value in measured.items():
        assert value == pytest.approx(e, abs=0.01), pair
