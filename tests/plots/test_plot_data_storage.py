"""The workers store what the figures need in ``plot_data`` (real engines, tiny inputs, a migrated
SQLite database, no broker): a squat study's panels and per-offset Cp; realisation 0 of a campaign
cell's downsampled time history, without changing the engine's record."""
from __future__ import annotations

import numpy as np
import pytest
from sqlalchemy import select

from app.core.models import CampaignRealisation, Job, PlotDatum
from app.plots.squat import pressure_data
from tests.service.test_campaign_workers import running_campaign, task

pytestmark = pytest.mark.slow


@pytest.fixture
def db(campaign_db):  # the campaign tasks' database (tests/conftest.py), as in test_campaign_workers.py
    return campaign_db


def plot_rows(db, job_id) -> dict[str, dict]:
    with db.sessionmaker() as s:
        return {r.name: r.payload for r in s.scalars(select(PlotDatum).where(PlotDatum.job_id == job_id))}


def test_squat_worker_stores_panels_and_cp_per_offset_outside_the_result(db):
    from app.core.models import Organisation, utcnow
    from workers import squat
    from workers.config import load_worker_settings
    from workers.runner import run_job

    offsets = [0.0, 150.0]
    request = {"vessel": "mega-jumbo", "vessel_ref": {"catalogue": "mega-jumbo"},
               "canal": {"width_m": 600.0, "depth_m": 19.65, "points_y_z_m": None}, "offsets_m": offsets,
               "gm_m": 5.0, "required_ukc_m": 1.0, "mesh": "coarse"}
    with db.sessionmaker() as s, s.begin():
        org = Organisation(name="alpha")
        s.add(org)
        s.flush()
        job = Job(org_id=org.id, kind="squat_study", status="queued", created_at=utcnow(), request=request,
                  progress_total=2, max_attempts=3, time_limit_s=600)
        s.add(job)
        s.flush()
        job_id = job.id
    assert run_job(job_id, squat.run, settings=load_worker_settings()) == "succeeded"
    with db.sessionmaker() as s:
        job = s.get(Job, job_id)
        result = dict(job.result)
        result["offsets"] = [r.payload for r in job.offset_results]
    assert "panels" not in result  # the main result stays lean
    rows = plot_rows(db, job_id)
    assert set(rows) == {"squat-panels", "squat-cp/0", "squat-cp/1"}
    n = len(rows["squat-panels"]["faces"])
    assert n == result["n_panels"]  # the solver's own panels, one Cp each
    cp0, cp1 = (np.array(rows[f"squat-cp/{i}"]["cp"]) for i in (0, 1))
    assert cp0.shape == cp1.shape == (n,) and [rows[f"squat-cp/{i}"]["offset_m"] for i in (0, 1)] == offsets
    assert np.all(cp0 <= 1.0 + 1e-9)  # Cp = 1 - |v|^2/U^2 never exceeds the stagnation value
    # the ship off the centre line sees a different flow: not the centre-line Cp again
    assert np.max(np.abs(cp1 - cp0)) > 1e-3
    data = pressure_data(result, request, rows["squat-panels"], {0: rows["squat-cp/0"], 1: rows["squat-cp/1"]},
                         offset_m=150.0)
    assert sum(len(p.patches.values) for p in data.panels) == n


def test_campaign_realisation_0_stores_its_time_history_and_the_record_is_the_engines(db):
    from solvers.seakeeping.campaign import load_campaign, run_campaign_realisation
    from tests.service.test_campaign_api import campaign

    job_id, lease = running_campaign(db)
    assert task(lease, 1, 0) == "stored"
    rows = plot_rows(db, job_id)
    assert set(rows) == {"time-history/1"}
    h = rows["time-history/1"]
    with db.sessionmaker() as s:
        rec = s.scalars(select(CampaignRealisation.record).where(
            CampaignRealisation.job_id == job_id, CampaignRealisation.cell_index == 1,
            CampaignRealisation.realisation_index == 0)).one()
    direct = run_campaign_realisation(load_campaign(campaign()), 1, 0)
    for k in ("wall_s", "realtime_factor"):
        rec.pop(k), direct.pop(k)
    assert rec == direct  # keeping the simulation changes nothing in the record
    assert abs(h["step_s"] - 0.5) < 1e-9
    assert abs(h["t_s"][-1] - rec["simulated_s"]) <= 0.5
    kept = np.array(h["roll_deg"])[np.array(h["t_s"]) >= h["ramp_s"]]
    assert np.max(np.abs(kept)) <= rec["roll_max_abs_deg"] + 1e-3  # subsampled: never beyond the full record
    assert np.max(np.abs(kept)) > 0.5 * rec["roll_max_abs_deg"]
