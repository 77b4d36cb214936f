"""Rate limits (issue 18 item 16): 400 bad keys in a row were all answered 401, never 429. Now failed
authentication is limited hardest (the documented default, 10 a minute per client), then per key and
per client; every refusal a 429 problem with ``Retry-After``. Counters in memory (embedded default) or
in Redis (shared by API processes)."""
from __future__ import annotations

import contextlib
import os

import pytest
from fastapi.testclient import TestClient

from app.core.settings import Settings
from app.main import create_app
from tests.conftest import require

pytestmark = pytest.mark.slow


@contextlib.contextmanager
def client(service, **limits):  # noqa: F811
    """The service's app with ``limits`` (others: the documented defaults)."""
    defaults = {k: f.default for k, f in Settings.model_fields.items() if k.startswith("rate_limit_")}
    settings = service.settings.model_copy(update={**defaults, **limits})
    with TestClient(create_app(settings)) as c:
        yield c


def assert_429(r) -> int:
    assert r.status_code == 429, (r.status_code, r.text)
    assert r.headers["content-type"].startswith("application/problem+json")
    body = r.json()
    assert body["type"] == "/problems/rate-limited" and body["status"] == 429
    retry_after_s = int(r.headers["retry-after"])
    assert 1 <= retry_after_s <= 3600
    return retry_after_s


def test_400_bad_keys_meet_429_after_ten(service):  # noqa: F811
    with client(service) as c:
        answers = [c.get("/v1/vessels", headers={"X-API-Key": f"fw_guess_{i:04d}"}) for i in range(400)]
        codes = [r.status_code for r in answers]
        assert codes[:10] == [401] * 10 and set(codes[10:]) == {429}, codes[:20]
        assert assert_429(answers[-1]) <= 60
        assert "failed authentications" in answers[-1].json()["detail"]
        # the guessing client is refused even with a good key until the window moves on
        assert_429(c.get("/v1/vessels", headers=service.h()))
        # probes are never limited
        assert c.get("/healthz").status_code == 200


def test_a_busy_key_is_limited_and_others_are_not(service):  # noqa: F811
    with client(service, rate_limit_per_key="5/minute") as c:
        codes = [c.get("/v1/vessels", headers=service.h("alpha")).status_code for _ in range(6)]
        assert codes == [200] * 5 + [429]
        r = c.get("/v1/vessels", headers=service.h("alpha"))
        assert 50 <= assert_429(r) <= 60 and "API key" in r.json()["detail"]
        assert c.get("/v1/vessels", headers=service.h("beta")).status_code == 200


def test_one_client_is_limited_over_every_key(service):  # noqa: F811
    with client(service, rate_limit_per_client="4/second") as c:
        codes = [c.get("/v1/vessels", headers=service.h(org)).status_code for org in ("alpha", "beta") * 3]
        assert codes[:4] == [200] * 4 and codes[4:] == [429, 429]
        assert assert_429(c.get("/v1/vessels", headers=service.h())) == 1


def test_limits_off_and_bad_settings(service):  # noqa: F811
    with client(service, rate_limit_enabled=False, rate_limit_auth_failures="1/minute") as c:
        assert {c.get("/v1/vessels", headers={"X-API-Key": "nope"}).status_code for _ in range(5)} == {401}
    with pytest.raises(ValueError, match="rate_limit_per_key"):
        Settings(rate_limit_per_key="lots")


def test_the_suite_s_own_settings_do_not_throttle(service):  # noqa: F811
    """The API tests send hundreds of calls in a row: their settings raise the limits."""
    codes = {service.client.get("/v1/vessels", headers={"X-API-Key": "bad"}).status_code for _ in range(50)}
    assert codes == {401}


@pytest.mark.integration
def test_redis_counters_are_shared_by_api_processes(service):  # noqa: F811
    url = os.environ.get("FAIRWAY_TEST_REDIS_URL")
    require(bool(url), "FAIRWAY_TEST_REDIS_URL (Redis) not set")
    import redis

    redis.Redis.from_url(url).flushdb()
    limits = {"rate_limit_storage_url": url, "rate_limit_per_key": "6/minute"}
    with client(service, **limits) as one, client(service, **limits) as two:  # two API processes
        codes = [c.get("/v1/vessels", headers=service.h()).status_code for c in (one, two) * 4]
        assert codes == [200] * 6 + [429, 429]
