"""A campaign's worker process group SIGKILLed at random moments, N times (issue 8, long version).

Starts the API (``fairway serve --workers 0``) on a private ``FAIRWAY_HOME`` (embedded default;
PostgreSQL + Redis with ``--backend postgres-redis`` and ``FAIRWAY_TEST_DATABASE_URL`` /
``FAIRWAY_TEST_REDIS_URL``), submits a small seakeeping campaign, then ``--kills`` times: starts a
``fairway worker``, waits until it makes progress (claims a new attempt of the campaign or stores a
realisation), lets it run for a random 0-5 s more (seeded), SIGKILLs its whole process group (the
reaper takes the stale attempt back after the heartbeat timeout, 6 s here).
A last worker finishes the campaign. Meanwhile the same campaign is computed undisturbed with the
library in a separate process. Checks, printed and reflected in the exit status:

* the campaign succeeded, every realisation row exists exactly once with its own seed;
* every cell summary equals the undisturbed one (same seeds -> same numbers);
* figures: rows stored at each kill, attempts, time to finish after the last kill.

``FAIRWAY_JOB_MAX_ATTEMPTS`` is set to kills + 2 (each kill of a running attempt costs one).
The fast CI version (one kill) is tests/service/test_campaign_faults.py.

Run: ``OMP_NUM_THREADS=1 python benchmarks/campaign_kills.py [--kills 10] [--realisations 4]``
"""
from __future__ import annotations

import argparse
import contextlib
import random
import signal
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.service._service_procs import (  # noqa: E402
    TERMINAL,
    Api,
    Proc,
    backend_env,
    create_key,
    free_port,
    leftover_processes,
    service_env,
)
from tests.service.test_campaign_api import campaign  # noqa: E402
from tests.service.test_campaign_e2e import expected_rows, get, realisation_rows, submit, wait  # noqa: E402
from tests.service.test_campaign_faults import undisturbed_summaries  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--kills", type=int, default=10)
    p.add_argument("--realisations", type=int, default=16, help="realisations per cell (2 cells)")
    p.add_argument("--backend", choices=["embedded", "postgres-redis"], default="embedded")
    p.add_argument("--seed", type=int, default=8)
    p.add_argument("--timeout-s", type=float, default=900)
    args = p.parse_args(argv)
    if not 0 <= args.kills <= 50:
        p.error("--kills 0..50 (0: the control, an undisturbed service run)")
    import os
    import tempfile

    hull_data = os.environ.get("FAIRWAY_HULL_DATA") or str(ROOT.parent / "shared" / "hulls")
    rng = random.Random(args.seed)
    body = campaign(realisations_per_cell=args.realisations)
    work = Path(tempfile.mkdtemp(prefix="fairway-kills-"))
    home = work / "home"
    t_start = time.monotonic()
    ok = True
    with contextlib.ExitStack() as stack:
        env = service_env(home, FAIRWAY_HULL_DATA=hull_data, FAIRWAY_JOB_MAX_ATTEMPTS=str(args.kills + 2),
                          **backend_env(args.backend, stack))
        api = Api(f"http://127.0.0.1:{free_port()}", {"alpha": create_key(env, "alpha")})
        api_proc = Proc.start("api", env, "serve", "--port", api.base_url.rsplit(":", 1)[1], "--workers", "0",
                              log_dir=work)
        procs = [api_proc]
        kills: list[dict] = []
        try:
            api.wait_healthy(api_proc)
            job_id = submit(api, "alpha", body)
            reference: list = []
            ref_errors: list[str] = []

            def run_reference() -> None:
                try:
                    reference.extend(undisturbed_summaries(env, body))
                except BaseException as exc:  # reported below
                    ref_errors.append(f"{type(exc).__name__}: {str(exc)[-2000:]}")

            ref = threading.Thread(target=run_reference)
            ref.start()
            for i in range(args.kills):
                worker = Proc.start(f"worker-{i + 1}", env, "worker", "--concurrency", "1", log_dir=work)
                procs.append(worker)
                # wait until this worker makes progress (claims a new attempt, or stores a realisation:
                # realisation tasks already sent run without a new claim), then a random moment later
                attempt = kills[-1]["attempts"] if kills else 0
                done = kills[-1]["done"] if kills else -1
                job = wait(api, "alpha", job_id, lambda j, attempt=attempt, done=done: j["status"] in TERMINAL or (
                    j["status"] == "running" and (j["attempts"] > attempt or j["progress"]["done"] > done)),
                    args.timeout_s, tuple(procs))
                delay = rng.uniform(0.0, 5.0)
                time.sleep(delay)
                job = get(api, "alpha", job_id).json()
                if job["status"] in TERMINAL:
                    print(f"campaign {job['status']} before kill {i + 1}")
                    break
                worker.kill_group(signal.SIGKILL)
                worker.popen.wait(10)
                kills.append({"after_s": round(delay, 2), "status": job["status"], "done": job["progress"]["done"],
                              "rows": len(realisation_rows(env, job_id)), "attempts": job["attempts"]})
                print(f"kill {i + 1}: {delay:.1f} s into attempt {job['attempts']}, {job['status']}, "
                      f"{kills[-1]['rows']} rows stored", flush=True)
            t_last = time.monotonic()
            final = Proc.start("worker-final", env, "worker", "--concurrency", "1", log_dir=work)
            procs.append(final)
            job = wait(api, "alpha", job_id, lambda j: j["status"] in TERMINAL, args.timeout_s, tuple(procs))
            done_s = time.monotonic() - t_last
            ref.join(args.timeout_s)
            if ref_errors or not reference:
                print("the undisturbed reference run failed:", ref_errors or "no result")
            rows = realisation_rows(env, job_id)
            cells = get(api, "alpha", f"{job_id}/cells").json()["items"]
            same = len(cells) == len(reference) and all(
                {k: v for k, v in got.items() if k != "index"} == {k: v for k, v in want.items() if k != "index"}
                for got, want in zip(cells, reference, strict=False))
            for got, want in zip(cells, reference, strict=False):
                diff = sorted(k for k in set(got) | set(want) if k != "index" and got.get(k) != want.get(k))
                if diff:
                    print(f"cell {got.get('index')}: differs from the undisturbed run in {diff}")
                    for k in diff[:6]:
                        print(f"    {k}: service {got.get(k)!r} vs undisturbed {want.get(k)!r}")
            checks = {
                "succeeded": job["status"] == "succeeded",
                "rows exactly once with their seeds": rows == expected_rows(body),
                "cell summaries equal the undisturbed run": same,
            }
            n_real = 2 * args.realisations
            print(f"\n{args.backend}: {len(kills)} kills of {args.kills}, campaign of {n_real} realisations; "
                  f"attempts {job['attempts']}; finished {done_s:.1f} s after the last kill, "
                  f"{time.monotonic() - t_start:.0f} s in all")
            for name, passed in checks.items():
                print(f"  {'ok  ' if passed else 'FAIL'} {name}")
                ok = ok and passed
        finally:
            for proc in procs:
                proc.stop()
        left = leftover_processes(home)
        if left:
            print("processes left behind:", left)
            ok = False
    print(f"logs: {work}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
