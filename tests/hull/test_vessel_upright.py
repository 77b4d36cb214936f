"""Vessel.upright_hydrostatics: the hydrostatics load_vessel computed for KM,
reused, and recomputed when the draught or the hull changes."""
from __future__ import annotations

from dataclasses import asdict, replace

from solvers.hull.hydrostatics import hydrostatics
from solvers.hull.vessel import load_vessel


def test_upright_hydrostatics_equal_a_fresh_computation():
    v = load_vessel("mega-jumbo")  # gm_m given: load_vessel computed KM
    assert v._upright is not None
    h = v.upright_hydrostatics()
    assert asdict(h) == asdict(hydrostatics(v.hull.mesh, v.draft_m))
    h.kg_m = 1.0  # a copy: the stored one is not changed
    assert v.upright_hydrostatics().kg_m is None


def test_upright_hydrostatics_follow_draft_and_hull():
    v = load_vessel("mega-jumbo")
    deeper = replace(v, draft_m=0.9 * v.draft_m)
    assert deeper.upright_hydrostatics().displacement_m3 == hydrostatics(v.hull.mesh, 0.9 * v.draft_m).displacement_m3
    assert deeper.upright_hydrostatics().displacement_m3 < v.upright_hydrostatics().displacement_m3
    moved = replace(v, hull=replace(v.hull, mesh=v.hull.mesh.translated(dz=1.0)))
    assert moved.upright_hydrostatics().displacement_m3 == hydrostatics(moved.hull.mesh, v.draft_m).displacement_m3
    assert moved.upright_hydrostatics().displacement_m3 < v.upright_hydrostatics().displacement_m3
