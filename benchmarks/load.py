"""Load test of a real ``fairway serve`` on loopback: N concurrent clients for D seconds.

Starts ``fairway serve --workers W`` in its own process group with a private
``FAIRWAY_HOME`` (embedded SQLite + SQLite broker by default; PostgreSQL and
Redis with ``--database-url`` / ``--broker-url``), creates two organisations'
keys, then:

1. **baseline**: one client, each read endpoint ``--baseline-n`` times, idle
   service (latency without contention, measured in the same run);
2. **load**: ``--clients`` (50) asyncio clients for ``--duration-s`` seconds,
   each looping over a weighted mix: poll one of its studies (40 %), list its
   studies (20 %), read a result file (10 %, 409 until the study succeeded),
   list vessels / the catalogue / ``/healthz`` (25 % together) and submit a
   squat study (5 %, at most ``--max-jobs`` in all, spread over the run;
   ``--study-mesh`` / ``--study-offsets``, default medium, 4 offsets);
3. **drain**: waits up to ``--drain-s`` for every submitted study to finish; the share of
   the load during which a job was running comes from their ``started_at`` / ``finished_at``.

Printed: requests per second, per endpoint n / p50 / p99 / max (ms) and the
ratio of the loaded p50 to the baseline p50, errors (any 5xx, any status not
expected for that endpoint, any transport error; target 0), and how the
submitted studies ended. Per process group (the API processes, the job worker
and its pool, the private PostgreSQL's processes, the load client): the nice
value, CPU used and the time spent runnable but waiting for a CPU (Linux
schedstat, all threads), i.e. whether the worker runs niced and how long the
API waited for a time slice. ``--out FILE.json`` writes the same figures.
The client runs on the same machine as the server (2 shared cores in CI):
figures are an upper bound of what the service itself costs.

Run (embedded default, short):
``OMP_NUM_THREADS=1 python benchmarks/load.py --duration-s 30 --drain-s 120``
Issue-8 runs (docs/reliability.md): ``--duration-s 120 --api-processes 2`` with ``--think-s 0``
(saturation) and ``--think-s 0.5``, embedded and ``--private-servers`` (PostgreSQL + Redis).
"""
from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from datetime import UTC, datetime
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
_BIN = Path(sys.executable).parent / "fairway"
FAIRWAY = [str(_BIN)] if _BIN.exists() else [
    sys.executable, "-c", "import sys; from app.cli import main; sys.exit(main(sys.argv[1:]))"]

STUDY = {"vessel": "mega-jumbo", "canal": {"width_m": 600, "depth_m": 19.65}, "offsets_m": [0.0],
         "gm_m": 5.0, "required_ukc_m": 1.0, "mesh": "coarse"}
TERMINAL = ("succeeded", "failed", "cancelled")
PG_DATA: Path | None = None  # data folder of the private PostgreSQL cluster (--private-servers)

# endpoint label -> statuses that are a correct answer under load
EXPECTED = {
    "GET /v1/squat-studies/{id}": {200},
    "GET /v1/squat-studies": {200},
    "GET /v1/squat-studies/{id}/result.json": {200, 409},
    "GET /v1/vessels": {200},
    "GET /v1/catalogue/vessels": {200},
    "GET /healthz": {200},
    "POST /v1/squat-studies": {202},
}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def percentile_ms(values: list[float], q: float) -> float:
    if not values:
        return float("nan")
    v = sorted(values)
    i = min(len(v) - 1, max(0, round(q / 100 * (len(v) - 1))))
    return 1000 * v[i]


class Stats:
    """Latencies and statuses per endpoint label; transport errors (no answer) counted apart."""

    def __init__(self):
        self.lat: dict[str, list[float]] = defaultdict(list)
        self.status: dict[str, dict[int, int]] = defaultdict(lambda: defaultdict(int))
        self.transport_errors = 0
        self.samples: list[str] = []

    def record(self, label: str, status: int | None, dt: float, note: str = "") -> None:
        self.lat[label].append(dt)
        if status is None:
            self.transport_errors += 1
        else:
            self.status[label][status] += 1
        if (status is None or status not in EXPECTED[label]) and len(self.samples) < 20:
            self.samples.append(f"{label}: {status if status is not None else note}")


async def call(client: httpx.AsyncClient, stats: Stats, label: str, method: str, url: str, **kw):
    t0 = time.perf_counter()
    try:
        r = await client.request(method, url, **kw)
    except httpx.HTTPError as exc:
        stats.record(label, None, time.perf_counter() - t0, type(exc).__name__)
        return None
    stats.record(label, r.status_code, time.perf_counter() - t0)
    return r


class Service:
    """``fairway serve`` in its own process group on a free loopback port."""

    def __init__(self, args):
        self.home = Path(tempfile.mkdtemp(prefix="fairway-load-"))
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        env = {k: v for k, v in os.environ.items() if not k.startswith("FAIRWAY_") or k == "FAIRWAY_HULL_DATA"}
        # one client sending hundreds of requests a second: measure the service, not its rate limits
        env.update({"FAIRWAY_HOME": str(self.home), "OMP_NUM_THREADS": "1", "PYTHONUNBUFFERED": "1",
                    "FAIRWAY_RATE_LIMIT_ENABLED": "false",
                    "PYTHONPATH": str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")})
        if args.database_url:
            env["FAIRWAY_DATABASE_URL"] = args.database_url
        if args.broker_url:
            env["FAIRWAY_BROKER_URL"] = args.broker_url
        self.env = env
        self.log = open(self.home / "serve.log", "wb")
        self.proc = None
        self.args = args

    def migrate(self) -> None:
        subprocess.run([*FAIRWAY, "db", "upgrade"], env=self.env, capture_output=True, timeout=300, check=True)

    def key(self, org: str) -> str:
        out = subprocess.run([*FAIRWAY, "keys", "create", "--org", org], env=self.env, capture_output=True,
                             text=True, timeout=120, check=True).stdout
        return out.strip().splitlines()[-1]

    def start(self) -> None:
        self.proc = subprocess.Popen(
            [*FAIRWAY, "serve", "--host", "127.0.0.1", "--port", str(self.port), "--workers", str(self.args.workers),
             "--api-processes", str(self.args.api_processes)],
            env=self.env, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise SystemExit(f"fairway serve exited with {self.proc.returncode}; log: {self.home / 'serve.log'}")
            try:
                if httpx.get(self.url + "/healthz", timeout=2).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            time.sleep(0.5)
        raise SystemExit("fairway serve did not become healthy within 120 s")

    def stop(self) -> None:
        if self.proc is None or self.proc.poll() is not None:
            return
        os.killpg(self.proc.pid, signal.SIGTERM)
        try:
            self.proc.wait(30)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(10)


async def baseline(url: str, key: str, job_id: str, n: int) -> Stats:
    stats = Stats()
    h = {"X-API-Key": key}
    async with httpx.AsyncClient(base_url=url, headers=h, timeout=30) as c:
        for _ in range(n):
            await call(c, stats, "GET /v1/squat-studies/{id}", "GET", f"/v1/squat-studies/{job_id}")
            await call(c, stats, "GET /v1/squat-studies", "GET", "/v1/squat-studies")
            await call(c, stats, "GET /v1/squat-studies/{id}/result.json", "GET",
                       f"/v1/squat-studies/{job_id}/result.json")
            await call(c, stats, "GET /v1/vessels", "GET", "/v1/vessels")
            await call(c, stats, "GET /v1/catalogue/vessels", "GET", "/v1/catalogue/vessels")
            await call(c, stats, "GET /healthz", "GET", "/healthz")
    return stats


async def load(url: str, keys: list[str], seed_jobs: dict[str, list[str]], args) -> tuple[Stats, list, float]:
    stats = Stats()
    submitted: list[tuple[str, str]] = []  # (key, job id)
    stop_at = time.monotonic() + args.duration_s
    study = dict(STUDY, mesh=args.study_mesh, offsets_m=[20.0 * i for i in range(args.study_offsets)])
    # submissions spread over the run (at most one per duration / max_jobs), so the workers stay busy
    budget = {"jobs": args.max_jobs, "next_s": time.monotonic()}
    spacing_s = args.duration_s / args.max_jobs if args.max_jobs else 0.0

    async def client(i: int) -> None:
        rng = random.Random(i)
        key = keys[i % len(keys)]
        mine = list(seed_jobs[key])
        async with httpx.AsyncClient(base_url=url, headers={"X-API-Key": key}, timeout=30) as c:
            while time.monotonic() < stop_at:
                if args.think_s > 0:  # a user's pause between requests (exponential, mean think_s)
                    await asyncio.sleep(rng.expovariate(1 / args.think_s))
                x = rng.random()
                if x < 0.05 and budget["jobs"] > 0 and time.monotonic() >= budget["next_s"]:
                    budget["jobs"] -= 1
                    budget["next_s"] = time.monotonic() + spacing_s
                    r = await call(c, stats, "POST /v1/squat-studies", "POST", "/v1/squat-studies", json=study)
                    if r is not None and r.status_code == 202:
                        mine.append(r.json()["id"])
                        submitted.append((key, r.json()["id"]))
                elif x < 0.45:
                    await call(c, stats, "GET /v1/squat-studies/{id}", "GET", f"/v1/squat-studies/{rng.choice(mine)}")
                elif x < 0.65:
                    await call(c, stats, "GET /v1/squat-studies", "GET", "/v1/squat-studies?page_size=20")
                elif x < 0.75:
                    await call(c, stats, "GET /v1/squat-studies/{id}/result.json", "GET",
                               f"/v1/squat-studies/{rng.choice(mine)}/result.json")
                elif x < 0.85:
                    await call(c, stats, "GET /v1/vessels", "GET", "/v1/vessels")
                elif x < 0.95:
                    await call(c, stats, "GET /v1/catalogue/vessels", "GET", "/v1/catalogue/vessels")
                else:
                    await call(c, stats, "GET /healthz", "GET", "/healthz")

    t0 = time.perf_counter()
    await asyncio.gather(*(client(i) for i in range(args.clients)))
    return stats, submitted, time.perf_counter() - t0


def cpu_s(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` so far (Linux /proc; 0 if gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def api_pids(serve_pid: int) -> list[int]:
    """``fairway serve`` and its API processes (uvicorn's spawned children), not the job worker
    (its own session) nor multiprocessing's resource tracker."""
    pids = [serve_pid]
    try:
        kids = Path(f"/proc/{serve_pid}/task/{serve_pid}/children").read_text().split()
    except OSError:
        kids = []
    for k in kids:
        try:
            if b"spawn_main" in Path(f"/proc/{k}/cmdline").read_bytes():
                pids.append(int(k))
        except OSError:
            pass
    return pids


def children(pid: int) -> list[int]:
    try:
        return [int(k) for k in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []


def descendants(pid: int) -> list[int]:
    out, todo = [], children(pid)
    while todo:
        k = todo.pop()
        out.append(k)
        todo.extend(children(k))
    return out


def worker_pids(serve_pid: int) -> list[int]:
    """The job worker ``fairway serve`` started (``fairway worker``) and its Celery pool processes."""
    for k in children(serve_pid):
        try:
            if b"\0worker\0" in Path(f"/proc/{k}/cmdline").read_bytes():
                return [k, *descendants(k)]
        except (OSError, IndexError):
            pass
    return []


def postgres_pids() -> list[int]:
    """The private PostgreSQL cluster's server processes (postmaster and backends), if this run started one."""
    if PG_DATA is None:
        return []
    try:
        postmaster = int((PG_DATA / "postmaster.pid").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return []
    return [postmaster, *descendants(postmaster)]


def sched(pid: int) -> tuple[float, float, int | None]:
    """(CPU s, run-queue wait s, nice) of process ``pid``, all its threads: Linux
    /proc/PID/task/TID/schedstat (time on a CPU and time spent runnable but waiting for one, ns;
    live threads only) and the nice field of /proc/PID/stat; zeros if gone."""
    run_s = wait_s = 0.0
    try:
        nice = int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[16])
        tasks = list(Path(f"/proc/{pid}/task").iterdir())
    except (OSError, ValueError, IndexError):
        return 0.0, 0.0, None
    for t in tasks:
        try:
            run_ns, wait_ns, _ = (t / "schedstat").read_text().split()
        except (OSError, ValueError):
            continue
        run_s, wait_s = run_s + int(run_ns) / 1e9, wait_s + int(wait_ns) / 1e9
    return run_s, wait_s, nice


class Scheduling:
    """CPU and run-queue wait of process groups over the load: a group starved of CPU waits long
    runnable (the API waiting for a time slice is the latency tail on a shared machine).
    ``groups``: name -> function listing the group's pids, called at the start and at the end
    (processes started during the load, e.g. PostgreSQL backends of new pool connections, count
    from zero)."""

    def __init__(self, groups: dict):
        self.groups = groups
        self.t0 = {g: {p: sched(p) for p in pids()} for g, pids in groups.items()}

    def stop(self, elapsed_s: float, requests: int) -> dict:
        out = {}
        for g, pids in self.groups.items():
            now = {p: sched(p) for p in pids()}
            before = self.t0[g]
            cpu = sum(v[0] - before.get(p, (0.0, 0.0))[0] for p, v in now.items())
            wait = sum(v[1] - before.get(p, (0.0, 0.0))[1] for p, v in now.items())
            out[g] = {"processes": len(now), "nice": sorted({v[2] for v in now.values() if v[2] is not None}),
                      "cpu_core": cpu / elapsed_s, "runqueue_wait_s": wait,
                      "wait_share": wait / (cpu + wait) if cpu + wait > 0 else float("nan"),
                      "wait_ms_per_request": 1000 * wait / max(requests, 1)}
        return out


def drain(url: str, jobs: list[tuple[str, str]], timeout_s: float, ended: dict | None = None) -> dict[str, int]:
    """Wait for the jobs to end; returns counts per final status (``ended``: job id -> final JSON)."""
    deadline = time.monotonic() + timeout_s
    final: dict[str, str] = {}
    ended = {} if ended is None else ended
    with httpx.Client(base_url=url, timeout=30) as c:
        while time.monotonic() < deadline and len(final) < len(jobs):
            for key, job_id in jobs:
                if job_id in final:
                    continue
                r = c.get(f"/v1/squat-studies/{job_id}", headers={"X-API-Key": key})
                if r.status_code == 200 and r.json()["status"] in TERMINAL:
                    final[job_id] = r.json()["status"]
                    ended[job_id] = r.json()
            time.sleep(1.0)
    counts: dict[str, int] = defaultdict(int)
    for _, job_id in jobs:
        counts[final.get(job_id, "not finished")] += 1
    return dict(counts)


def busy_fraction(ended: dict, window: tuple[datetime, datetime]) -> float:
    """Share of the load window during which at least one job was running (its started_at ..
    finished_at, as the API reports them)."""
    spans = sorted((datetime.fromisoformat(j["started_at"]), datetime.fromisoformat(j["finished_at"]))
                   for j in ended.values() if j.get("started_at") and j.get("finished_at"))
    t0, t1 = window
    busy, cursor = 0.0, t0
    for a, b in spans:
        a, b = max(a, cursor), min(b, t1)
        if b > a:
            busy += (b - a).total_seconds()
            cursor = b
    return busy / (t1 - t0).total_seconds()


def report(base: Stats, loaded: Stats, elapsed_s: float, jobs: dict[str, int], args) -> dict:
    total = sum(len(v) for v in loaded.lat.values())
    rows = []
    for label in EXPECTED:
        lat = loaded.lat.get(label, [])
        b50 = percentile_ms(base.lat.get(label, []), 50)
        p50 = percentile_ms(lat, 50)
        rows.append({"endpoint": label, "n": len(lat), "p50_ms": p50, "p99_ms": percentile_ms(lat, 99),
                     "max_ms": 1000 * max(lat) if lat else float("nan"), "baseline_p50_ms": b50,
                     "p50_ratio_vs_baseline": p50 / b50 if b50 == b50 and b50 > 0 else float("nan"),
                     "statuses": {str(k): v for k, v in sorted(loaded.status.get(label, {}).items())}})
    errors = loaded.transport_errors + sum(n for r in rows for s, n in r["statuses"].items()
                                           if int(s) not in EXPECTED[r["endpoint"]])
    out = {"clients": args.clients, "duration_s": round(elapsed_s, 1), "requests": total,
           "requests_per_s": total / elapsed_s, "errors": errors, "error_samples": loaded.samples,
           "endpoints": rows, "submitted_jobs": jobs, "workers": args.workers,
           "api_processes": args.api_processes, "think_s": args.think_s, "cpus": os.cpu_count(),
           "loadavg_1min_before_after": [round(x, 2) for x in args.loadavg],
           "study": {"mesh": args.study_mesh, "offsets": args.study_offsets},
           "worker_busy_fraction": args.busy,
           "api_cpu_ms_per_request": 1000 * args.cpu["api_cpu_s"] / max(total, 1),
           "api_cpu_share_of_one_core": args.cpu["api_cpu_s"] / elapsed_s,
           "client_cpu_share_of_one_core": args.cpu["client_cpu_s"] / elapsed_s,
           "scheduling": args.scheduling,
           "backend": "postgresql+redis" if args.database_url else "embedded (SQLite)"}
    print(f"\n{args.clients} clients (think {args.think_s} s), {elapsed_s:.1f} s, {total} requests, "
          f"{out['requests_per_s']:.0f} req/s, errors {errors}  [{out['backend']}, workers {args.workers}, "
          f"API processes {args.api_processes}; load average before/after {args.loadavg} on {os.cpu_count()} CPUs]")
    print(f"{'endpoint':42} {'n':>6} {'p50 ms':>8} {'p99 ms':>8} {'max ms':>8} {'base p50':>9} {'ratio':>6}")
    for r in rows:
        print(f"{r['endpoint']:42} {r['n']:6d} {r['p50_ms']:8.1f} {r['p99_ms']:8.1f} {r['max_ms']:8.1f} "
              f"{r['baseline_p50_ms']:9.1f} {r['p50_ratio_vs_baseline']:6.1f}")
    print(f"API CPU {out['api_cpu_ms_per_request']:.2f} ms per request, {out['api_cpu_share_of_one_core']:.2f} "
          f"core; load client {out['client_cpu_share_of_one_core']:.2f} core")
    for g, v in args.scheduling.items():
        print(f"  {g}: {v['processes']} processes, nice {v['nice']}, {v['cpu_core']:.2f} core, waited runnable "
              f"{v['runqueue_wait_s']:.1f} s ({100 * v['wait_share']:.0f} % of its runnable time, "
              f"{v['wait_ms_per_request']:.2f} ms per request)")
    print("submitted studies:", jobs, f"({args.study_mesh} mesh, {args.study_offsets} offsets); a job running "
          f"during {100 * args.busy:.0f} % of the load")
    for e in loaded.samples:
        print("  error:", e)
    return out


def _with_private_servers(argv: list[str]) -> int:
    sys.path.insert(0, str(ROOT))
    from tests.hardening._servers import PrivatePostgres, PrivateRedis

    pg, rd = PrivatePostgres(), PrivateRedis()
    if pg.bin is None:
        raise SystemExit("no PostgreSQL binaries under /usr/lib/postgresql")
    pg.init()
    pg.start()
    global PG_DATA
    PG_DATA = Path(pg.data)
    try:
        rd.start()
        try:
            return main([*argv, "--database-url", pg.url, "--broker-url", rd.url])
        finally:
            rd.kill()
    finally:
        pg.stop()


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--clients", type=int, default=50)
    p.add_argument("--duration-s", type=float, default=120.0)
    p.add_argument("--drain-s", type=float, default=300.0)
    p.add_argument("--max-jobs", type=int, default=20, help="squat studies submitted during the load, at most")
    p.add_argument("--workers", type=int, default=1, help="fairway serve --workers")
    p.add_argument("--api-processes", type=int, default=1, help="fairway serve --api-processes")
    p.add_argument("--think-s", type=float, default=0.0,
                   help="mean pause of each client between requests (exponential); 0: back to back (saturation)")
    p.add_argument("--baseline-n", type=int, default=20)
    p.add_argument("--study-mesh", choices=["coarse", "medium", "fine"], default="medium",
                   help="mesh of the studies submitted during the load (the seed studies are coarse)")
    p.add_argument("--study-offsets", type=int, default=4, help="offsets per submitted study (1..16)")
    p.add_argument("--database-url", default=None)
    p.add_argument("--broker-url", default=None)
    p.add_argument("--private-servers", action="store_true",
                   help="start a throw-away PostgreSQL cluster and Redis (tests/hardening/_servers.py; root, "
                        "PostgreSQL binaries, a postgres user) and use them")
    p.add_argument("--out", type=Path, default=None)
    args = p.parse_args(argv)
    if args.private_servers:
        return _with_private_servers([a for a in (sys.argv[1:] if argv is None else argv) if a != "--private-servers"])
    if not 1 <= args.study_offsets <= 16:
        p.error("--study-offsets 1..16")
    if not 1 <= args.clients <= 500 or not 0 < args.duration_s <= 3600:
        p.error("--clients 1..500 and --duration-s (0, 3600] (a bounded run)")

    svc = Service(args)
    try:
        svc.migrate()
        keys = [svc.key("load-alpha"), svc.key("load-beta")]
        svc.start()
        seed_jobs: dict[str, list[str]] = {}
        with httpx.Client(base_url=svc.url, timeout=30) as c:
            for key in keys:
                r = c.post("/v1/squat-studies", json=STUDY, headers={"X-API-Key": key})
                r.raise_for_status()
                seed_jobs[key] = [r.json()["id"]]
        seeded = [(k, j) for k, js in seed_jobs.items() for j in js]
        print("waiting for the seed studies to finish (a result to read)...", drain(svc.url, seeded, args.drain_s))
        base = asyncio.run(baseline(svc.url, keys[0], seed_jobs[keys[0]][0], args.baseline_n))
        args.loadavg = [os.getloadavg()[0]]
        window = [datetime.now(UTC)]
        pids = api_pids(svc.proc.pid)
        api_cpu0, client_cpu0 = sum(map(cpu_s, pids)), time.process_time()
        serve_pid = svc.proc.pid
        scheduling = Scheduling({"api": lambda: api_pids(serve_pid), "worker": lambda: worker_pids(serve_pid),
                                 "postgresql": postgres_pids, "load client": lambda: [os.getpid()]})
        loaded, submitted, elapsed = asyncio.run(load(svc.url, keys, seed_jobs, args))
        args.loadavg.append(os.getloadavg()[0])
        window.append(datetime.now(UTC))
        args.cpu = {"api_cpu_s": sum(map(cpu_s, pids)) - api_cpu0, "client_cpu_s": time.process_time() - client_cpu0}
        args.scheduling = scheduling.stop(elapsed, sum(len(v) for v in loaded.lat.values()))
        ended: dict = {}
        jobs = drain(svc.url, submitted, args.drain_s, ended)
        args.busy = busy_fraction(ended, tuple(window))
        out = report(base, loaded, elapsed, jobs, args)
        if args.out:
            args.out.write_text(json.dumps(out, indent=1))
        return 0 if out["errors"] == 0 and set(jobs) <= {"succeeded"} else 1
    finally:
        svc.stop()
        print(f"service log: {svc.home / 'serve.log'}")


if __name__ == "__main__":
    sys.exit(main())
