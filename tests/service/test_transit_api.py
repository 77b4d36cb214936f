"""Transit plans over the API: submission validated by the library before anything is stored (the
issue's four bad inputs among the 422s, each naming the field, in a batch too), the job's progress
and time limit, tenancy, idempotency, and one small plan through the worker's body to its
departures."""
from __future__ import annotations

import copy

import pytest
from sqlalchemy import func, select, update

from app.core import transits
from app.core.db import session_scope
from app.core.models import Job, PlotDatum, TransitDeparture
from tests.service._api_support import assert_problem
from tests.transit._cases import T0, hours, series_tide

PATH = "/v1/transit-plans"


def plan(**over) -> dict:
    """Two rectangular legs without waves, a series tide over 12 h, departures over 6 h every 10 min;
    a 5 m tide lattice (two squat levels a leg: the worker test runs in well under a minute)."""
    d = {
        "name": "api test", "vessel": "mega-jumbo", "draught_fore_m": 17.0, "draught_aft_m": 17.0, "gm_m": 5.0,
        "squat": {"method": "double_body", "mesh": "coarse", "tide_step_m": 5.0},
        "tide": series_tide([0.3, 0.9, 1.7, 2.6, 2.9, 2.4, 1.6, 0.8, 0.35, 0.6, 1.4, 2.2, 2.8]),
        "route": [
            {"name": "a", "length_m": 6000.0, "speed_m_s": 4.0, "allowance_m": 0.3,
             "canal": {"width_m": 600.0, "depth_m": 18.4}},
            {"name": "b", "length_m": 3000.0, "speed_m_s": 3.0, "allowance_m": 0.3, "tide_lag_s": 1200.0,
             "canal": {"width_m": 500.0, "depth_m": 18.8}},
        ],
        "departures": {"start_utc": T0, "end_utc": hours(6.0), "step_s": 600.0},
        "criterion": {"max_p_touch": 1e-4, "min_net_ukc_m": 1.5},
    }
    d.update(copy.deepcopy(over))
    return d


def with_leg(i: int, **over) -> dict:
    d = plan()
    d["route"][i].update(over)
    return d


def post(svc, body, org="alpha", **headers):
    return svc.client.post(PATH, json=body, headers=svc.h(org, **headers))


def _count(svc, model) -> int:
    with session_scope(svc.settings) as s:
        return s.scalar(select(func.count()).select_from(model))


#: the issue's four bad inputs, then others of the library's rules and the service's vessel rule
BAD = [
    (with_leg(1, length_m=0.0), "route.1.length_m"),
    # 14 m charted: 14 + 2.9 m of tide at most is not deeper than the 17 m draught
    (with_leg(0, canal={"width_m": 600.0, "depth_m": 14.0}), "route.0.canal.depth_m"),
    (with_leg(1, canal={"points_y_z_m": [[-250, 0], [-150, -13.0], [150, -13.0], [250, 0]]}),
     "route.1.canal.points_y_z_m"),
    # 12 h of tide; the last departure at 11:40 spends 11:40-12:05 in leg a
    (plan(departures={"start_utc": T0, "end_utc": hours(11 + 2 / 3), "step_s": 600.0}), "tide.series.times_utc"),
    (plan(departures={"start_utc": T0, "end_utc": hours(6.0), "step_s": 0}), "departures.step_s"),
    (plan(departures={"start_utc": T0, "end_utc": hours(6.0), "step_s": -600}), "departures.step_s"),
    (with_leg(0, speed_m_s=0), "route.0.speed_m_s"),
    # 12 m/s in 18.8 + 2.9 m of water: F_nh 0.82, refused by the squat solver at every tide level
    (with_leg(1, speed_m_s=12.0), "route.1.speed_m_s"),
    # 6 m/s in a 150 m wide canal 18.8 + 2.9 m deep: above 0.9 x Schijf's critical speed even at the top level
    (with_leg(1, speed_m_s=6.0, canal={"width_m": 150.0, "depth_m": 18.8}), "route.1.speed_m_s"),
    (with_leg(0, offset_m=290.0), "route.0.offset_m"),  # the hull side into the wall
    (with_leg(0, waves={"hs_m": 8.0, "tp_s": 5.0, "heading_deg": 180}), "route.0.waves.hs_m"),  # breaking
    (with_leg(0, colour="red"), "route.0.colour"),
    (plan(criterion={"max_p_touch": 1.5}), "criterion.max_p_touch"),
    (plan(route=[]), "route"),
    (plan(draught_fore_m=30.0), "draught_fore_m"),
    (plan(vessel="no-such-ship"), "vessel"),
    (plan(vessel="/etc/passwd"), "vessel"),  # never a server path
    (plan(vessel={"hull": {"parametric": "container"}}), "vessel"),  # nor an inline definition
    (plan(max_draught={"departure_utc": hours(9.0)}), "max_draught.departure_utc"),
]


@pytest.mark.parametrize("body, field", BAD, ids=[f for _, f in BAD])
def test_bad_plan_is_422_naming_the_field_and_nothing_is_stored(svc, body, field):
    r = assert_problem(post(svc, body), 422, field)
    assert r["type"] == "/problems/validation-error"
    batch = {"requests": [{"kind": "transit_plan", "request": plan()}, {"kind": "transit_plan", "request": body}]}
    assert_problem(svc.client.post("/v1/batches", json=batch, headers=svc.h()), 422, f"requests.1.request.{field}")
    assert svc.dispatch.enqueued == []
    assert _count(svc, Job) == 0  # the batch's first, valid, plan neither


def test_a_leg_the_squat_solver_refuses_at_every_tide_is_422_before_queueing(svc):
    r = assert_problem(post(svc, with_leg(1, speed_m_s=12.0)), 422, "route.1.speed_m_s")
    rule = r["errors"][0]["rule"]
    assert "leg 'b' at the highest tide level (5 m)" in rule and "depth Froude number" in rule, rule
    assert svc.dispatch.enqueued == [] and _count(svc, Job) == 0


def test_a_leg_above_the_sections_speed_limit_at_every_tide_is_422_before_queueing(svc):
    r = assert_problem(post(svc, with_leg(1, speed_m_s=6.0, canal={"width_m": 150.0, "depth_m": 18.8})), 422,
                       "route.1.speed_m_s")
    rule = r["errors"][0]["rule"]
    assert "leg 'b' at the highest tide level (5 m)" in rule and "critical (Schijf) speed" in rule, rule
    assert svc.dispatch.enqueued == [] and _count(svc, Job) == 0


def test_budget_refusal_names_the_count(svc):
    body = plan(squat={"tide_step_m": 0.05}, route=[{**plan()["route"][0], "length_m": 100.0}] * 200)
    r = assert_problem(post(svc, body), 422, "squat.tide_step_m")
    assert "more than the 2000 allowed" in r["errors"][0]["rule"]


def test_submit_answers_202_and_the_job_shows_the_plan(svc):
    r = post(svc, plan())
    assert r.status_code == 202, r.text
    job_id = r.json()["id"]
    assert r.headers["location"] == f"{PATH}/{job_id}"
    [(sent, kind, limit)] = svc.dispatch.enqueued
    assert (sent, kind) == (job_id, "transit_plan")
    # two legs x two levels (0 and 5 m) of a rectangular canal, coarse: base 120 + 60 s x 4 units, no waves
    assert limit == 120 + 60 * 4
    got = svc.client.get(r.headers["location"], headers=svc.h()).json()
    assert got["kind"] == "transit_plan" and got["status"] == "queued" and got["result"] is None
    assert got["progress"] == {"done": 0, "total": 2, "stage": "no worker running"}
    assert got["request"] == plan() and "vessel_ref" not in got["request"]
    listed = svc.client.get(PATH, headers=svc.h()).json()
    assert [j["id"] for j in listed["items"]] == [job_id]
    assert svc.client.get(PATH, params={"vessel": "dtc"}, headers=svc.h()).json()["items"] == []
    for sub in ("departures", "departures.csv", "windows.csv", "legs.csv", "result.json", "plots/clearance.svg",
                "plots/p-touch.png"):
        r = assert_problem(svc.client.get(f"{PATH}/{job_id}/{sub}", headers=svc.h()), 409)
        assert r["type"] == "/problems/plan-not-finished"


def test_time_limit_counts_sections_waves_and_the_free_surface(svc):
    from solvers.transit import load_transit

    s = svc.settings
    base = transits.transit_time_limit_s(load_transit(plan()), s)
    section = with_leg(1, canal={"points_y_z_m": [[-250, 0], [-150, -18.8], [150, -18.8], [250, 0]]})
    assert transits.transit_time_limit_s(load_transit(section), s) == base + 60 * 2 * (transits.SECTION_WORK - 1)
    waves = with_leg(0, waves={"hs_m": 1.0, "tp_s": 10.0, "heading_deg": 180})
    waves["hydrodynamics"] = {"panels": 300, "n_omega": 12, "depth_ratios": [1.1, 1.2, "inf"]}
    assert transits.transit_time_limit_s(load_transit(waves), s) == base + 3 * transits.HYDRO_DEPTH_S
    fs = plan(squat={"method": "free_surface", "tide_step_m": 5.0})
    assert transits.transit_time_limit_s(load_transit(fs), s) > 10 * base
    finer = plan(squat={"tide_step_m": 0.5})  # levels 0 .. 3 m: 7 a leg
    assert transits.transit_time_limit_s(load_transit(finer), s) == 120 + 60 * 14
    from solvers.transit.plan import MAX_RESOLVES  # the maximum draught re-plans the route at most this often

    deeper = plan(max_draught={"departure_utc": T0})
    assert transits.transit_time_limit_s(load_transit(deeper), s) == \
        s.job_base_time_s + (1 + MAX_RESOLVES) * (base - s.job_base_time_s)


def test_other_organisations_see_nothing(svc):
    job_id = post(svc, plan()).json()["id"]
    for sub in ("", "/departures", "/departures.csv", "/legs.csv", "/result.json", "/plots/clearance.svg"):
        assert_problem(svc.client.get(f"{PATH}/{job_id}{sub}", headers=svc.h("beta")), 404)
    assert svc.client.get(PATH, headers=svc.h("beta")).json()["items"] == []
    assert_problem(svc.client.post(f"/v1/jobs/{job_id}/cancel", headers=svc.h("beta")), 404)
    assert svc.client.get(f"{PATH}/{job_id}").status_code == 401
    # a squat study is not a transit plan
    from tests.service._api_support import study

    sq = svc.client.post("/v1/squat-studies", json=study(), headers=svc.h()).json()["id"]
    assert_problem(svc.client.get(f"{PATH}/{sq}", headers=svc.h()), 404)


def test_idempotency_key_replays_the_first_answer(svc):
    first = post(svc, plan(), **{"Idempotency-Key": "plan-1"})
    again = post(svc, plan(), **{"Idempotency-Key": "plan-1"})
    assert first.status_code == again.status_code == 202
    assert again.json() == first.json() and again.headers["location"] == first.headers["location"]
    assert again.headers.get("idempotent-replayed") == "true"
    assert len(svc.dispatch.enqueued) == 1
    assert_problem(post(svc, plan(name="other"), **{"Idempotency-Key": "plan-1"}), 422, "Idempotency-Key")


def test_batch_of_plans_and_a_study(svc):
    from tests.service._api_support import study

    r = svc.client.post("/v1/batches", json={"requests": [
        {"kind": "transit_plan", "request": plan()}, {"kind": "squat_study", "request": study()}]},
        headers=svc.h())
    assert r.status_code == 202, r.text
    assert [(j["index"], j["kind"]) for j in r.json()["jobs"]] == [(0, "transit_plan"), (1, "squat_study")]
    plan_id = r.json()["jobs"][0]["id"]
    assert svc.client.get(f"{PATH}/{plan_id}", headers=svc.h()).json()["batch_id"] == r.json()["id"]
    cancelled = svc.client.post(f"/v1/jobs/{plan_id}/cancel", headers=svc.h())
    assert cancelled.status_code == 200 and cancelled.json()["status"] == "cancelled"


def test_openapi_declares_the_plan_routes(svc):
    paths = svc.client.get("/openapi.json").json()["paths"]
    op = paths[PATH]["post"]
    assert "requestBody" in op and set(op["responses"]) >= {"202", "401", "422"}
    for sub, media in (("departures.csv", "text/csv"), ("windows.csv", "text/csv"), ("legs.csv", "text/csv"),
                       ("result.json", "application/json")):
        got = paths[f"{PATH}/{{job_id}}/{sub}"]["get"]
        assert media in got["responses"]["200"]["content"]
        assert set(got["responses"]) >= {"200", "401", "404", "409"}
    assert set(paths[f"{PATH}/{{job_id}}/departures"]["get"]["responses"]) >= {"200", "401", "404", "409", "422"}


def test_departure_pages_and_filter(svc):
    """Keyset pages over stored departure rows (no worker: rows written as the worker writes them)."""
    job_id = post(svc, plan()).json()["id"]
    n = 25
    with session_scope(svc.settings) as s:
        for i in range(n):
            s.add(TransitDeparture(job_id=job_id, departure_index=i, go=i % 3 != 0, payload={
                "departure_utc": hours(i / 6), "p_touch": 0.0, "expected_touches": 0.0, "min_net_ukc_m": 1.0 + i,
                "limiting_leg": "a", "limiting_keel_point": "bow", "limiting_time_utc": hours(i / 6),
                "touch_leg": None, "go": i % 3 != 0}))
        s.execute(update(Job).where(Job.id == job_id).values(status="succeeded", result={"n_departures": n}))
    url = f"{PATH}/{job_id}/departures"
    page = svc.client.get(url, params={"page_size": 10}, headers=svc.h()).json()
    seen = [d["index"] for d in page["items"]]
    while page["next_page_token"]:
        page = svc.client.get(url, params={"page_size": 10, "page_token": page["next_page_token"]},
                              headers=svc.h()).json()
        seen += [d["index"] for d in page["items"]]
    assert seen == list(range(n))
    no = svc.client.get(url, params={"go": "false"}, headers=svc.h()).json()["items"]
    assert [d["index"] for d in no] == [0, 3, 6, 9, 12, 15, 18, 21, 24]
    assert_problem(svc.client.get(url, params={"page_token": "garbage!"}, headers=svc.h()), 422, "page_token")
    # no clearance row stored (no worker ran): that figure is unavailable, the other is drawn from the rows
    r = assert_problem(svc.client.get(f"{PATH}/{job_id}/plots/clearance.svg", headers=svc.h()), 409)
    assert r["type"] == "/problems/plot-unavailable"
    assert svc.client.get(f"{PATH}/{job_id}/plots/p-touch.svg", headers=svc.h()).status_code == 200


@pytest.mark.timeout(600)
def test_plan_through_the_api_and_the_worker(svc):
    """Submit over the API, run the stored job with the worker's body: the departures, windows and
    legs are the library's own plan of the same definition, the progress counts the legs, and the
    solves are cached where ``fairway transit`` looks (a second plan solves nothing)."""
    import solvers.transit.squat_grid as squat_grid
    from solvers.transit import plan_transit
    from workers import transit
    from workers.config import WorkerSettings
    from workers.runner import run_job

    r = post(svc, plan())
    assert r.status_code == 202, r.text
    job_id = r.json()["id"]
    assert run_job(job_id, transit.run, settings=WorkerSettings(home=svc.settings.home)) == "succeeded"
    job = svc.client.get(f"{PATH}/{job_id}", headers=svc.h()).json()
    assert job["status"] == "succeeded" and job["progress"]["done"] == job["progress"]["total"] == 2
    res = job["result"]
    assert res["solves"]["squat_levels_solved"] == 4 and "departures" not in res
    before = squat_grid.SOLVE_COUNT["squat"]
    direct = plan_transit(plan(), cache_dir=svc.settings.home / "cache" / "transit")
    assert squat_grid.SOLVE_COUNT["squat"] == before  # the worker's solves, read back
    assert res["windows"] == direct["windows"] and res["windows"]
    assert res["n_departures"] == len(direct["departures"]) == 37
    assert 0 < res["n_go"] == sum(d["go"] for d in direct["departures"]) < 37
    for got, want in zip(res["legs"], direct["legs"], strict=False):
        assert got["squat"] == want["squat"] and got["name"] == want["name"]
        assert got["window_min_net_ukc_m"] < got["window_max_net_ukc_m"]
    page = svc.client.get(f"{PATH}/{job_id}/departures", params={"page_size": 10}, headers=svc.h()).json()
    assert [{k: v for k, v in d.items() if k != "index"} for d in page["items"]] == direct["departures"][:10]
    # the lowest net clearance over the route of each departure is the lowest of its legs'
    legs_min = min(leg["window_min_net_ukc_m"] for leg in res["legs"])
    assert legs_min == pytest.approx(min(d["min_net_ukc_m"] for d in direct["departures"]), abs=1e-12)
    with session_scope(svc.settings) as s:
        assert s.scalar(select(func.count()).select_from(TransitDeparture)
                        .where(TransitDeparture.job_id == job_id)) == 37
    # a second attempt (a lost worker's re-run) replaces the rows, never adds
    with session_scope(svc.settings) as s:
        s.execute(update(Job).where(Job.id == job_id).values(status="queued"))
    assert run_job(job_id, transit.run, settings=WorkerSettings(home=svc.settings.home)) == "succeeded"
    with session_scope(svc.settings) as s:
        assert s.scalar(select(func.count()).select_from(TransitDeparture)
                        .where(TransitDeparture.job_id == job_id)) == 37
    _check_files(svc, job_id, res, direct)


def _check_files(svc, job_id, res, direct):
    """The files of the succeeded plan: the library's departures, windows and legs, round-trip exact."""
    import csv
    import io
    import json

    from solvers.transit import parse_utc

    def get(name):
        r = svc.client.get(f"{PATH}/{job_id}/{name}", headers=svc.h())
        assert r.status_code == 200, r.text
        assert r.headers["content-disposition"] == f'attachment; filename="transit-plan-{job_id}-{name}"'
        return r

    r = get("departures.csv")
    assert r.headers["content-type"].startswith("text/csv")
    rows = list(csv.DictReader(io.StringIO(r.text)))
    assert len(rows) == len(direct["departures"])
    assert list(rows[0]) == ["index", "departure_utc", "p_touch", "expected_touches", "min_net_ukc_m",
                             "limiting_leg", "limiting_keel_point", "limiting_time_utc", "touch_leg", "go"]
    for i, (row, want) in enumerate(zip(rows, direct["departures"], strict=True)):
        assert int(row["index"]) == i and row["departure_utc"] == want["departure_utc"]
        assert float(row["p_touch"]) == want["p_touch"] and float(row["min_net_ukc_m"]) == want["min_net_ukc_m"]
        assert row["go"] == ("true" if want["go"] else "false")
        assert row["limiting_leg"] == want["limiting_leg"] and row["touch_leg"] == (want["touch_leg"] or "")

    wins = list(csv.DictReader(io.StringIO(get("windows.csv").text)))
    assert [(w["open_utc"], w["close_utc"]) for w in wins] == [(w["open_utc"], w["close_utc"])
                                                               for w in direct["windows"]]
    for w in wins:
        assert float(w["duration_s"]) == parse_utc("c", w["close_utc"]) - parse_utc("o", w["open_utc"])

    legs = list(csv.DictReader(io.StringIO(get("legs.csv").text)))
    assert [leg["name"] for leg in legs] == ["a", "b"]
    for row, want, got in zip(legs, direct["legs"], res["legs"], strict=False):
        assert float(row["length_m"]) == want["length_m"] and float(row["charted_depth_m"]) == want["charted_depth_m"]
        assert float(row["window_min_net_ukc_m"]) == got["window_min_net_ukc_m"]
        solved = [(z, r) for z, r in zip(want["squat"]["levels_m"], want["squat"]["results"],
                                         strict=True) if "refused" not in r]
        assert [float(z) for z in row["squat_levels_m"].split(";")] == [z for z, _ in solved]
        assert [float(x) for x in row["sinkage_max_m"].split(";")] == [r["sinkage_max_m"] for _, r in solved]
        assert row["hs_m"] == "" and row["sigma_bow_m"] == ""  # no waves on these legs

    r = get("result.json")
    assert r.headers["content-type"] == "application/json"
    body = json.loads(r.text)
    shown = svc.client.get(f"{PATH}/{job_id}", headers=svc.h()).json()
    assert {k: v for k, v in body.items() if k != "departures"} == shown
    assert [{k: v for k, v in d.items() if k != "index"} for d in body["departures"]] == direct["departures"]

    for name in ("departures.csv", "windows.csv", "legs.csv", "result.json"):
        assert_problem(svc.client.get(f"{PATH}/{job_id}/{name}", headers=svc.h("beta")), 404)
        assert svc.client.get(f"{PATH}/{job_id}/{name}").status_code == 401

    # the figures, from the stored clearance row and departures
    for fig in ("clearance", "p-touch"):
        for fmt, magic in (("svg", b"<svg"), ("png", b"\x89PNG")):
            r = svc.client.get(f"{PATH}/{job_id}/plots/{fig}.{fmt}", headers=svc.h())
            assert r.status_code == 200, r.text
            assert magic in r.content[:500]
        assert_problem(svc.client.get(f"{PATH}/{job_id}/plots/{fig}.svg", headers=svc.h("beta")), 404)
    with session_scope(svc.settings) as s:
        row = s.get(PlotDatum, (job_id, PlotDatum.TRANSIT_CLEARANCE)).payload
    assert row["departures_utc"] == [d["departure_utc"] for d in direct["departures"]] and row["stride"] == 1
    assert [leg["name"] for leg in row["legs"]] == ["a", "b"] and row["legs"][1]["start_m"] == 6000.0
    for j, leg in enumerate(res["legs"]):
        assert min(row["min_net_ukc_m"][j]) == pytest.approx(leg["window_min_net_ukc_m"], abs=1e-3)
    # per departure, the route's minimum is its legs' lowest (to the stored mm)
    for k, d in enumerate(direct["departures"]):
        assert min(row["min_net_ukc_m"][0][k], row["min_net_ukc_m"][1][k]) == pytest.approx(d["min_net_ukc_m"],
                                                                                           abs=6e-4)


@pytest.mark.timeout(600)
def test_a_plan_cancelled_while_it_runs_stops_and_stores_nothing(svc):
    """Cancelled over the API once its first leg is solved: the worker's body stops at its next
    progress report, the job stays cancelled and no departure or figure row is written."""
    from workers import transit
    from workers.config import WorkerSettings
    from workers.runner import run_job

    job_id = post(svc, plan()).json()["id"]
    seen = []

    def body(ctx):
        report = ctx.progress

        def progress(done, total):
            seen.append(done)
            if done == 1:
                assert svc.client.post(f"/v1/jobs/{job_id}/cancel", headers=svc.h()).status_code == 200
            report(done, total)

        ctx.progress = progress
        return transit.run(ctx)

    assert run_job(job_id, body, settings=WorkerSettings(home=svc.settings.home)) == "cancelled"
    assert seen[:2] == [0, 1] and max(seen) <= 2
    job = svc.client.get(f"{PATH}/{job_id}", headers=svc.h()).json()
    assert job["status"] == "cancelled" and job["result"] is None
    assert _count(svc, TransitDeparture) == 0 and _count(svc, PlotDatum) == 0
