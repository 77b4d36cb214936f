"""PostgreSQL stopped for 30 s under the production shape, with a study running (issue 8, long version).

Starts throw-away PostgreSQL and Redis servers (tests/hardening/_servers.py: root, PostgreSQL
binaries, a ``postgres`` user), ``fairway serve --workers 0`` and one ``fairway worker``, submits
two squat studies, and once the first is running crashes PostgreSQL (``pg_ctl stop -m
immediate``) for ``--outage-s`` seconds. Meanwhile a client loops over a study read, the study
list, a submission, the vessel list and ``/healthz``. Then PostgreSQL is started again.

Checks, printed and reflected in the exit status:

* during the outage every answer is a 503 problem+json (``/problems/database-unavailable``, or
  ``unhealthy`` for ``/healthz``) within ``--answer-bound-s`` (no hang, no 500, no database URL);
* after it, the API accepts a submission again (time to the first 202);
* every study submitted before the outage and after it succeeds, each offset's result stored
  exactly once; submissions refused during the outage left no job behind.

The workers' clocks are the tests' fast ones (heartbeat timeout 6 s): the worker cannot write its
heartbeat while the database is down, so its attempt is taken back once PostgreSQL is back and
run again (attempt 2), which is what a production reaper does after ``FAIRWAY_HEARTBEAT_TIMEOUT_S``
(120 s by default). The fast CI version (in-process API, 5 s) is
tests/hardening/test_database_outage.py.

Run: ``OMP_NUM_THREADS=1 python benchmarks/fault_postgres_outage.py [--outage-s 30]``
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.hardening._servers import PrivatePostgres, PrivateRedis  # noqa: E402
from tests.service._service_procs import (  # noqa: E402
    TERMINAL,
    Api,
    Proc,
    create_key,
    free_port,
    leftover_processes,
    offset_rows,
    service_env,
)

STUDY = {"vessel": "mega-jumbo", "canal": {"width_m": 600, "depth_m": 19.65}, "offsets_m": [0.0, 60.0, 120.0],
         "gm_m": 5.0, "required_ukc_m": 1.0, "mesh": "coarse"}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--outage-s", type=float, default=30.0)
    p.add_argument("--answer-bound-s", type=float, default=5.0)
    p.add_argument("--timeout-s", type=float, default=600.0)
    args = p.parse_args(argv)
    if not 0 < args.outage_s <= 600:
        p.error("--outage-s in (0, 600]")
    import os

    from app.migrate import upgrade

    hull_data = os.environ.get("FAIRWAY_HULL_DATA") or str(ROOT.parent / "shared" / "hulls")
    work = Path(tempfile.mkdtemp(prefix="fairway-pg-outage-"))
    home = work / "home"
    pg, rd = PrivatePostgres(), PrivateRedis()
    if pg.bin is None:
        raise SystemExit("no PostgreSQL binaries under /usr/lib/postgresql")
    pg.init()
    pg.start()
    rd.start()
    procs: list[Proc] = []
    problems: list[str] = []
    try:
        upgrade(pg.url)
        env = service_env(home, FAIRWAY_HULL_DATA=hull_data, FAIRWAY_DATABASE_URL=pg.url,
                          FAIRWAY_BROKER_URL=rd.url)
        api = Api(f"http://127.0.0.1:{free_port()}", {"alpha": create_key(env, "alpha")})
        procs.append(Proc.start("api", env, "serve", "--port", api.base_url.rsplit(":", 1)[1], "--workers", "0",
                                log_dir=work))
        procs.append(Proc.start("worker", env, "worker", "--concurrency", "1", log_dir=work))
        api.wait_healthy(procs[0])
        h = api.h("alpha")
        accepted = [api.submit_squat("alpha", STUDY) for _ in range(2)]
        at_crash = api.wait_job("alpha", accepted[0], lambda j: j["status"] != "queued", 120, tuple(procs))
        pg.crash()
        t_crash = time.monotonic()
        calls = [("GET", f"/v1/squat-studies/{accepted[0]}", None), ("GET", "/v1/squat-studies", None),
                 ("POST", "/v1/squat-studies", STUDY), ("GET", "/v1/vessels", None), ("GET", "/healthz", None)]
        statuses: Counter = Counter()
        slowest = 0.0
        with httpx.Client(base_url=api.base_url, headers=h, timeout=60) as c:
            while time.monotonic() - t_crash < args.outage_s:
                for method, url, body in calls:
                    t0 = time.monotonic()
                    r = c.request(method, url, json=body)
                    dt = time.monotonic() - t0
                    slowest = max(slowest, dt)
                    slug = r.json().get("type", "") if r.headers.get("content-type", "").startswith(
                        "application/problem+json") else r.headers.get("content-type", "")
                    statuses[(r.status_code, slug)] += 1
                    leaks = "postgres@" in r.text or str(pg.port) in r.text
                    if r.status_code != 503 or not slug.startswith("/problems/") or dt > args.answer_bound_s or leaks:
                        problems.append(f"{method} {url}: {r.status_code} in {dt:.2f} s {r.text[:200]}")
                time.sleep(0.2)
            pg.start()
            t_back = time.monotonic()
            while True:
                r = c.post("/v1/squat-studies", json=STUDY)
                if r.status_code == 202 or time.monotonic() - t_back > 60:
                    break
                time.sleep(0.3)
            first_202_s = time.monotonic() - t_back
            if r.status_code != 202:
                problems.append(f"no 202 within 60 s of PostgreSQL being back: {r.status_code} {r.text[:200]}")
            else:
                accepted.append(r.json()["id"])
        jobs = [api.wait_job("alpha", j, lambda j: j["status"] in TERMINAL, args.timeout_s, tuple(procs))
                for j in accepted]
        done_s = time.monotonic() - t_back
        listed = {j["id"] for j in httpx.get(f"{api.base_url}/v1/squat-studies", headers=h, timeout=30,
                                             params={"page_size": 100}).json()["items"]}
        if listed != set(accepted):
            problems.append(f"jobs listed {sorted(listed)} != accepted {sorted(accepted)}")
        for j in jobs:
            if j["status"] != "succeeded":
                problems.append(f"study {j['id']} {j['status']}: {j.get('error')}")
            elif offset_rows(env, j["id"]) != list(enumerate(STUDY["offsets_m"])):
                problems.append(f"study {j['id']}: offset rows {offset_rows(env, j['id'])}")
        n = sum(statuses.values())
        print(f"PostgreSQL down {args.outage_s:g} s (first study {at_crash['status']}, "
              f"progress {at_crash['progress']} at the crash): {n} answers "
              f"{dict(statuses)}, slowest {1000 * slowest:.0f} ms")
        print(f"back: first 202 after {1000 * first_202_s:.0f} ms; all {len(jobs)} studies "
              f"{Counter(j['status'] for j in jobs)} {done_s:.1f} s after the restart, "
              f"attempts {[j['attempts'] for j in jobs]}; each offset's result once: "
              f"{all(offset_rows(env, j['id']) == list(enumerate(STUDY['offsets_m'])) for j in jobs)}")
    finally:
        for proc in reversed(procs):
            proc.stop()
        rd.kill()
        pg.stop()
    left = leftover_processes(home)
    if left:
        problems.append(f"processes left: {left}")
    for line in problems[:20]:
        print("PROBLEM:", line)
    print("ok" if not problems else f"{len(problems)} problems; logs in {work}")
    return 0 if not problems else 1


if __name__ == "__main__":
    sys.exit(main())
