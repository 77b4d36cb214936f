"""Tenancy and secrets: every route with an id refuses another organisation's ids (404),
keys are stored only as hashes and compared with ``hmac.compare_digest``, no key
appears in logs or bodies, CORS is off unless configured, a revoked key is refused at
once. The routes are enumerated from the app, so a new endpoint is covered when added."""
from __future__ import annotations

import logging
import re

import pytest
from sqlalchemy import update

from app.core.db import session_scope
from app.core.models import Job
from tests.hardening.test_solver_properties import MEGA_JUMBO
from tests.service._api_support import assert_problem, study

pytestmark = pytest.mark.slow

VESSEL = dict(MEGA_JUMBO, name="alpha's ship")


def _alpha_objects(service) -> dict[str, str]:
    """Ids of alpha's squat study, seakeeping-campaign job, transit-plan job, batch and vessel."""
    c, h = service.client, service.h()
    ids = {"squat": c.post("/v1/squat-studies", json=study(), headers=h).json()["id"]}
    other = c.post("/v1/squat-studies", json=study(), headers=h).json()["id"]
    with session_scope(service.settings) as s:  # a job of the other kind, as the worker side would store it
        s.execute(update(Job).where(Job.id == other).values(kind="seakeeping_campaign"))
    ids["seakeeping"] = other
    plan = c.post("/v1/squat-studies", json=study(), headers=h).json()["id"]
    with session_scope(service.settings) as s:
        s.execute(update(Job).where(Job.id == plan).values(kind="transit_plan"))
    ids["transit"] = plan
    ids["batch"] = c.post("/v1/batches", json={"requests": [{"kind": "squat_study", "request": study()}]},
                          headers=h).json()["id"]
    r = c.post("/v1/vessels", json=VESSEL, headers=h)
    assert r.status_code == 201, r.text
    ids["vessel"] = r.json()["id"]
    return ids


def _id_for(path: str, param: str, ids: dict[str, str]) -> str | None:
    if param.endswith("_index"):  # a position inside alpha's object (cell_index): the object is alpha's
        return "0"
    if param == "vessel_id":
        return ids["vessel"]
    if param == "batch_id":
        return ids["batch"]
    if param == "job_id":
        return (ids["seakeeping"] if "seakeeping" in path
                else ids["transit"] if "transit-plans" in path else ids["squat"])
    return None


def id_routes(app) -> list[tuple[str, str, str]]:
    """(method, path template, id parameter) of every route in the spec taking an id in its path."""
    out = []
    for path, ops in app.openapi()["paths"].items():
        params = re.findall(r"{(\w+)}", path)
        for method in ops:
            for p in params:
                out.append((method.upper(), path, p))
    return out


def test_every_id_route_answers_404_to_another_organisation(service):
    ids = _alpha_objects(service)
    routes = id_routes(service.client.app)
    assert len(routes) >= 10, routes
    checked = 0
    for method, path, param in routes:
        if param == "name":  # the catalogue: readable by every organisation by design
            continue
        if param.endswith("_index"):  # not an id: the route's id parameter is checked in its own row
            continue
        url = path
        for each in re.findall(r"{(\w+)}", path):  # every parameter of the path gets a valid value
            value = _id_for(path, each, ids)
            assert value is not None, f"no id of alpha for {method} {path} ({each}): add it to _id_for"
            url = url.replace("{" + each + "}", value)
        value = _id_for(path, param, ids)
        kwargs = {"json": {}} if method == "POST" else {}
        beta = service.client.request(method, url, headers=service.h("beta"), **kwargs)
        assert_problem(beta, 404)
        assert value not in beta.json().get("detail", "") or "no " in beta.json()["detail"]
        alpha = service.client.request(method, url, headers=service.h("alpha"), **kwargs)
        assert alpha.status_code != 404, (method, url, alpha.text)  # the id is alpha's: found
        checked += 1
    assert checked >= 10
    # the lists show beta nothing of alpha's
    for path in ("/v1/squat-studies", "/v1/seakeeping-campaigns", "/v1/transit-plans",
                 "/v1/vessels?source=organisation"):
        assert service.client.get(path, headers=service.h("beta")).json()["items"] == []


def test_database_holds_no_plaintext_key(service):
    service.client.get("/v1/vessels", headers=service.h())
    blob = b"".join(p.read_bytes() for p in service.settings.home.glob("fairway.db*"))
    for key in service.keys.values():
        assert key.encode() not in blob
        assert key[12:].encode() not in blob  # not even the secret part
        assert key[:12].encode() in blob  # (the prefix is stored, so the check reads the right file)


def test_keys_are_compared_in_constant_time(service, monkeypatch):
    import hmac

    from app import auth

    calls = []
    real = hmac.compare_digest

    def spy(a, b):
        calls.append((a, b))
        return real(a, b)

    monkeypatch.setattr(auth.hmac, "compare_digest", spy)
    assert service.client.get("/v1/vessels", headers=service.h()).status_code == 200
    assert len(calls) == 1
    k = service.keys["alpha"]
    wrong_secret = k[:-4] + ("AAAA" if not k.endswith("AAAA") else "BBBB")
    assert_problem(service.client.get("/v1/vessels", headers={"X-API-Key": wrong_secret}), 401)
    unknown_prefix = "fw_" + "Z" * 43
    assert_problem(service.client.get("/v1/vessels", headers={"X-API-Key": unknown_prefix}), 401)
    assert len(calls) == 3  # a hit, a wrong secret and an unknown prefix all do one constant-time compare
    assert all(len(a) == len(b) == 64 for a, b in calls)  # sha256 hex digests, never the key itself


def test_no_key_in_logs_or_error_bodies(service, caplog):
    k = service.keys["alpha"]
    wrong = k[:-1] + ("x" if k[-1] != "x" else "y")
    caplog.set_level(logging.DEBUG)
    bodies = []
    for key in (k, wrong, "fw_short", "not-a-key"):
        h = {"X-API-Key": key}
        for r in (service.client.get("/v1/vessels", headers=h),
                  service.client.get("/v1/squat-studies/nope", headers=h),
                  service.client.post("/v1/squat-studies", json=study(canal={"width_m": -1}), headers=h),
                  service.client.get("/v1/no-such-route", headers=h)):
            bodies.append(r.text + " ".join(f"{a}: {b}" for a, b in r.headers.items()))
    text = caplog.text + "\n".join(bodies)
    for secret in (k, wrong, k[12:], service.keys["beta"]):
        assert secret not in text


def test_cors_is_off_unless_configured(service, tmp_path):
    preflight = {"Origin": "https://evil.example", "Access-Control-Request-Method": "GET",
                 "Access-Control-Request-Headers": "X-API-Key"}
    r = service.client.options("/v1/vessels", headers=preflight)
    assert "access-control-allow-origin" not in r.headers
    r = service.client.get("/v1/vessels", headers={**service.h(), "Origin": "https://evil.example"})
    assert r.status_code == 200 and "access-control-allow-origin" not in r.headers

    from fastapi.testclient import TestClient

    from app.main import create_app

    settings = service.settings.model_copy(update={"cors_origins": "https://harbour.example"})
    with TestClient(create_app(settings)) as c:
        ok = c.options("/v1/vessels", headers={**preflight, "Origin": "https://harbour.example"})
        assert ok.headers.get("access-control-allow-origin") == "https://harbour.example"
        bad = c.options("/v1/vessels", headers=preflight)
        assert "access-control-allow-origin" not in bad.headers


def test_cli_revoke_takes_effect_on_the_next_request(service, monkeypatch, capsys):
    from app.cli import main

    monkeypatch.setenv("FAIRWAY_HOME", str(service.settings.home))
    monkeypatch.delenv("FAIRWAY_DATABASE_URL", raising=False)
    assert main(["keys", "create", "--org", "alpha"]) == 0
    key = capsys.readouterr().out.strip().splitlines()[-1]
    assert service.client.get("/v1/vessels", headers={"X-API-Key": key}).status_code == 200
    assert main(["keys", "revoke", key[:12]]) == 0
    body = assert_problem(service.client.get("/v1/vessels", headers={"X-API-Key": key}), 401, "X-API-Key")
    assert key not in body["detail"]
    assert service.client.get("/v1/vessels", headers=service.h()).status_code == 200  # alpha's other key
