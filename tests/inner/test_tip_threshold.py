"""The slab FE's own threshold per tip mesh (inner.slab.tip_threshold) and one run's fit with it
(sulcasym.fe.fits.tip_mesh_keys)."""

import json
import math

import numpy as np
import pytest

from inner.slab import tip_threshold as tt
from inner.slab.simulation import SimulationSpec
from outer.errors import ParameterError, SulcasymError
from sulcasym.fe.fits import fit_with_threshold, simulation_keys, tip_mesh_keys


def test_family_is_the_unit_fan_of_one_face_supported_cells():
    # reason: only cells with the same mesh about the top crease share its eps_c error: the
    # unit fan (L = 2 or L/2 > 1.5), one face, sliding or bonded, no bending, no substrate;
    # quick and full meshes are different families
    full, quick = tt.family(SimulationSpec(L=8.0)), tt.family(SimulationSpec(L=8.0, quick=True))
    assert full == tt.family(SimulationSpec(support="bonded", L=2.0)) == "unit-fan n_seg=8 r_min=1e-05 aspect=1"
    assert quick == "unit-fan n_seg=6 r_min=0.0001 aspect=1"
    import dataclasses

    @dataclasses.dataclass(frozen=True)
    class UnitFan(SimulationSpec):
        def fine_mesh(self):
            return dataclasses.replace(super().fine_mesh(), fan="unit")

    assert tt.family(UnitFan(L=3.0)) == full  # the same mesh about the tip as L = 8
    for spec in (SimulationSpec(L=3.0), SimulationSpec(L=1.0), UnitFan(L=1.0), SimulationSpec(support="free", L=4.0),
                 SimulationSpec(support="free", L=4.0, faces="both"), SimulationSpec(L=8.0, l_r=1e-5)):
        assert tt.family(spec) is None, spec


def test_packaged_file_has_both_default_families_with_provenance():
    # reason: simulate uses the packaged values; they must load, validate and carry how they
    # were made; the FE threshold differs from the inner eps_c by the tip's error, a few 1e-6
    data = tt.load()
    for spec in (SimulationSpec(L=8.0), SimulationSpec(L=8.0, quick=True)):
        e = data["families"][tt.family(spec)]
        assert abs(e["eps_c_fe"] - e["eps_c_inner"]) < 2e-5 and e["n_branches"] >= 2
    assert "next_order_fe.py" in data["provenance"]["command"]


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d["families"][next(iter(d["families"]))].update(eps_c_fe=0.5), "eps_c_fe"),
    (lambda d: d["families"][next(iter(d["families"]))].update(spread=[0.0, 1.0]), "spread"),
    (lambda d: d["families"][next(iter(d["families"]))].update(eps_c_fe=0.3526), "eps_c_inner"),
    (lambda d: d["families"][next(iter(d["families"]))]["branches"].pop(), "branches"),
    (lambda d: d["families"][next(iter(d["families"]))].update(n_branches=1), "n_branches"),
    (lambda d: d.pop("provenance"), "provenance"),
    (lambda d: d.update(families={}), "families"),
])
def test_invalid_files_are_refused_naming_the_field(tmp_path, mutate, field):
    # reason: a corrupt cache must fail loudly with the file and the field, never be used
    data = tt.load()
    mutate(data)
    p = tmp_path / "t.json"
    p.write_text(json.dumps(data))
    with pytest.raises(ParameterError, match=field):
        tt.load(p)


def test_write_round_trips_and_missing_file_is_a_clean_error(tmp_path):
    # reason: written atomically and validated; a missing file says how to make one
    data = tt.load()
    p = tt.write(data, tmp_path / "t.json")
    assert tt.load(p) == data
    assert not [f for f in tmp_path.iterdir() if f.name.endswith(".tmp")]
    with pytest.raises(SulcasymError, match="write-tip-thresholds"):
        tt.load(tmp_path / "none.json")


def test_fit_with_threshold_recovers_alpha_and_cubic():
    # reason: with the threshold known the fit is linear and exact on the model (1e-9)
    h = np.linspace(0.003, 0.2, 25)
    e0 = 0.3525 + h**2 / (2 * 2.3) + 0.21 * h**3 - 1.5 * h**4
    f = fit_with_threshold(h, e0, 0.3525, (0.003, 0.2), (4,))
    assert f["alpha"] == pytest.approx(2.3, rel=1e-9) and f["kappa"] == pytest.approx(0.21, abs=1e-9)
    assert fit_with_threshold(h[:3], e0[:3], 0.3525, (0.003, 0.2), (4, 5)) is None


def test_tip_mesh_keys_use_the_stored_threshold_and_say_why_not():
    # reason: a branch made with the family's own threshold must give back its alpha and
    # cubic in every resolved window (the h^4 term is resolved, exact data: 1e-6), with the
    # cubic free and held at its true value; a cell outside the families gets NaN and a
    # note, not a silently wrong number
    spec = SimulationSpec(L=8.0)
    ec = tt.load()["families"][tt.family(spec)]["eps_c_fe"]
    h = np.geomspace(0.003, 0.22, 21)
    e0 = ec + h**2 / (2 * 2.38) + 0.25 * h**3 - 0.4 * h**4
    k = tip_mesh_keys(spec, h, e0, kappa_theory=0.25)
    assert k["tip_mesh_note"] == "" and k["eps_c_fe_tip_mesh"] == ec
    for key, want in (("alpha_fe_energy_tip_mesh", 2.38), ("kappa_fe_energy_tip_mesh", 0.25),
                      ("alpha_fe_constrained_energy_tip_mesh", 2.38)):
        lo, hi = k[key + "_spread"]
        assert k[key] == pytest.approx(want, rel=1e-6) and lo == pytest.approx(want, rel=1e-6)
        assert hi == pytest.approx(want, rel=1e-6)
    other = tip_mesh_keys(SimulationSpec(L=3.0), h, ec + h**2 / 5.0)
    assert other["tip_mesh_family"] is None and math.isnan(other["alpha_fe_energy_tip_mesh"])
    assert "not a pooled family" in other["tip_mesh_note"]


def test_simulate_record_carries_the_tip_mesh_keys():
    # reason: the keys reach `simulate --json` through simulation_keys (the record's finite-depth
    # part), with the theory's keys beside them; a refused pattern still gets them
    from sulcasym.constants import load_cached_constants

    spec = SimulationSpec(L=8.0, quick=True)
    ec = tt.load()["families"][tt.family(spec)]["eps_c_fe"]
    h = np.geomspace(0.003, 0.19, 16)
    e0 = ec + h**2 / (2 * 2.3) + 0.2 * h**3
    k = simulation_keys(spec, load_cached_constants(), h, e0 + h**2 / (2 * 2.3), e0)
    assert k["alpha_fe_energy_tip_mesh"] == pytest.approx(2.3, rel=1e-6) and "kappa_theory" in k
    # the cubic held at the theory's kappa_E (0.48 for L = 8), not this branch's 0.2 nor the
    # branch kappa: the record's value is tip_mesh_keys' with kappa_energy_route, and it differs
    # from the free fit's (the held cubic is not this branch's)
    from sulcasym.theory.next_order import next_order

    th = next_order(8.0, "sliding", "one", load_cached_constants())
    want = tip_mesh_keys(spec, h, e0, kappa_theory=th.kappa_energy_route)["alpha_fe_constrained_energy_tip_mesh"]
    assert k["alpha_fe_constrained_energy_tip_mesh"] == want
    assert abs(k["alpha_fe_constrained_energy_tip_mesh"] / k["alpha_fe_energy_tip_mesh"] - 1) > 1e-3
    assert k["tip_mesh_family"] == tt.family(spec) and k["tip_mesh_note"] == ""
