"""API keys: 401 without a valid key, keys stored hashed, revocation, tenancy (404 across organisations)."""
from __future__ import annotations

import hashlib

from sqlalchemy import select

from app.auth import create_key, revoke_key, verify_key
from app.core.db import session_scope
from app.core.models import ApiKey
from tests.service._api_support import assert_problem, study


def test_missing_and_wrong_key_are_401_problems(service):
    c = service.client
    body = assert_problem(c.get("/v1/squat-studies"), 401, "X-API-Key")
    assert body["type"] == "/problems/unauthorized"
    assert body["instance"] == "/v1/squat-studies"
    assert_problem(c.get("/v1/squat-studies", headers={"X-API-Key": "fw_notakeyatallnotakeyatall"}), 401)
    # a real key with its last character changed
    k = service.keys["alpha"]
    bad = k[:-1] + ("A" if k[-1] != "A" else "B")
    assert_problem(c.post("/v1/squat-studies", json=study(), headers={"X-API-Key": bad}), 401)
    assert c.get("/v1/squat-studies", headers=service.h()).status_code == 200


def test_keys_are_stored_hashed_and_revocable(service):
    key = service.keys["alpha"]
    with session_scope(service.settings) as s:
        rows = s.scalars(select(ApiKey)).all()
        assert all(key not in (r.key_hash, r.prefix) for r in rows)
        row = next(r for r in rows if r.prefix == key[:12])
        assert row.key_hash == hashlib.sha256(key.encode()).hexdigest()
        assert verify_key(s, key).id == row.id
        revoke_key(s, row.prefix)
    assert_problem(service.client.get("/v1/vessels", headers=service.h()), 401)
    # the other organisation is unaffected
    assert service.client.get("/v1/vessels", headers=service.h("beta")).status_code == 200


def test_two_keys_same_org_share_data(service):
    with session_scope(service.settings) as s:
        _, second = create_key(s, "alpha")
    r = service.client.post("/v1/squat-studies", json=study(), headers=service.h())
    job_id = r.json()["id"]
    assert service.client.get(f"/v1/squat-studies/{job_id}", headers={"X-API-Key": second}).status_code == 200


def test_tenancy_other_org_gets_404(service):
    c = service.client
    job_id = c.post("/v1/squat-studies", json=study(), headers=service.h("alpha")).json()["id"]
    assert c.get(f"/v1/squat-studies/{job_id}", headers=service.h("alpha")).status_code == 200
    assert_problem(c.get(f"/v1/squat-studies/{job_id}", headers=service.h("beta")), 404)
    assert_problem(c.post(f"/v1/jobs/{job_id}/cancel", headers=service.h("beta")), 404)
    assert c.get("/v1/squat-studies", headers=service.h("beta")).json()["items"] == []
    batch = c.post("/v1/batches", json={"requests": [{"kind": "squat_study", "request": study()}]},
                   headers=service.h("alpha")).json()
    assert_problem(c.get(f"/v1/batches/{batch['id']}", headers=service.h("beta")), 404)
    # still queued for its owner: beta's cancel did nothing
    assert c.get(f"/v1/squat-studies/{job_id}", headers=service.h("alpha")).json()["status"] == "queued"


def test_keys_cli_create_list_revoke(tmp_path, monkeypatch, capsys):
    from app.cli import main
    from app.core.db import dispose_all

    monkeypatch.setenv("FAIRWAY_HOME", str(tmp_path))
    monkeypatch.delenv("FAIRWAY_DATABASE_URL", raising=False)
    assert main(["keys", "create", "--org", "harbour"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    key = out[-1]
    assert key.startswith("fw_") and " " not in key
    assert main(["keys", "list"]) == 0
    listing = capsys.readouterr().out
    assert key[:12] in listing and "harbour" in listing and key not in listing
    assert main(["keys", "revoke", key[:12]]) == 0
    capsys.readouterr()
    assert main(["keys", "revoke", "nosuchkey"]) == 2
    with session_scope() as s:
        assert verify_key(s, key) is None
    dispose_all()
