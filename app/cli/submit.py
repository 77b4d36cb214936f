"""``fairway submit``: send a file of requests to a Fairway service and collect the results.

``FILE.json`` holds one request, a list of them, or a batch body
``{"requests": [{"kind": "squat_study", "request": {...}}, ...]}`` (kinds
``squat_study``, ``seakeeping_campaign``, ``transit_plan``). A bare request
object is a transit plan when it has ``route`` and ``departures`` (the
transit definition of docs/transits.md), else a squat study. The
requests are posted as batches of at most ``--batch-size`` (the server's
``FAIRWAY_MAX_BATCH_SIZE``, default 100), each with an ``Idempotency-Key``
derived from the file's content and the chunk's position, so running the
same command again after an interruption does not submit the work twice: the
server answers with the batches it already has. The command then polls the
batches, drawing a progress bar on stderr, and writes to the results folder
(``--out``, default ``FILE.results/``):

* ``NNNN-<job id>.json``: each job's final state (``GET /v1/squat-studies/{id}``,
  ``/v1/seakeeping-campaigns/{id}`` or ``/v1/transit-plans/{id}``, the result
  included) as soon as it finishes;
* ``summary.json``: index, job id, status and error of every request, and
  its key results (:func:`key_results`: per offset the deepest-corner sinkage,
  keel clearance and allowable speed of a squat study; the realisation count
  and the Hs limit of each line of a campaign; the departures that go, the
  tidal windows and the maximum draught of a transit plan).

Exit code 0 when every job succeeded, 1 when any failed or was cancelled or
the wait timed out (``--timeout-s``), 2 on bad input or an error answer.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import time
from pathlib import Path

from app.core.kinds import KINDS, TERMINAL_STATUSES, JobKind, JobStatus

from . import CLIError

TERMINAL = TERMINAL_STATUSES
JOB_PATHS = {kind: spec.path for kind, spec in KINDS.items()}
MAX_FILE_BYTES = 50 * 1024 * 1024


def register(subparsers) -> None:
    p = subparsers.add_parser("submit", help="submit a file of squat studies, campaigns or transit plans to a service; "
                                             "collect results")
    p.add_argument("file", metavar="FILE.json", help="a request, a list of requests, or a batch body")
    p.add_argument("--url", required=True, help="service base URL, e.g. http://127.0.0.1:8000")
    p.add_argument("--key", default=os.environ.get("FAIRWAY_API_KEY"),
                   help="API key (default: the FAIRWAY_API_KEY environment variable)")
    p.add_argument("--out", help="results folder (default FILE.results next to FILE)")
    p.add_argument("--batch-size", type=int, default=100, help="requests per batch (default 100)")
    p.add_argument("--poll-s", type=float, default=2.0, help="seconds between status polls (default 2)")
    p.add_argument("--timeout-s", type=float, default=None, help="give up waiting after this many seconds")
    p.set_defaults(func=_main)


def read_requests(path: Path) -> list[dict]:
    """The file's requests as batch items ``{"kind", "request"}``."""
    if not path.is_file():
        raise CLIError(f"{path}: no such file")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise CLIError(f"{path}: larger than {MAX_FILE_BYTES} bytes")
    try:
        data = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CLIError(f"{path}: not JSON ({exc})") from None
    if isinstance(data, dict) and "requests" in data:
        data = data["requests"]
    if isinstance(data, dict):
        data = [data]
    if not isinstance(data, list) or not data:
        raise CLIError(f"{path}: expected a request object, a non-empty list of them, or {{\"requests\": [...]}}")
    items = []
    for i, item in enumerate(data):
        if not isinstance(item, dict):
            raise CLIError(f"{path}: item {i} is not an object")
        if "kind" in item and "request" in item:
            items.append({"kind": item["kind"], "request": item["request"]})
        elif "route" in item and "departures" in item:  # a transit definition (docs/transits.md)
            items.append({"kind": JobKind.TRANSIT_PLAN, "request": item})
        else:
            items.append({"kind": JobKind.SQUAT_STUDY, "request": item})
    return items


class ProgressBar:
    """One line on stderr: redrawn in place on a terminal, printed on change otherwise."""

    def __init__(self, stream=None, width: int = 30):
        self.stream = stream or sys.stderr
        self.width = width
        self.tty = getattr(self.stream, "isatty", lambda: False)()
        self.last: str | None = None

    def show(self, jobs: list[dict]) -> None:
        total = len(jobs)
        finished = sum(j["status"] in TERMINAL for j in jobs)
        units_done = sum(j["progress"]["done"] for j in jobs)
        units_total = sum(j["progress"]["total"] for j in jobs) or 1
        counts = {s: sum(j["status"] == s for j in jobs)
                  for s in (JobStatus.RUNNING, JobStatus.FAILED, JobStatus.CANCELLED)}
        fill = int(round(self.width * units_done / units_total))
        # squat studies count offsets; campaigns realisations and transit plans legs: "units" for a mix
        squat = JobKind.SQUAT_STUDY
        unit = "offsets" if all(j.get("kind", squat) == squat for j in jobs) else "units"
        line = (f"[{'#' * fill}{'.' * (self.width - fill)}] {finished}/{total} jobs finished, "
                f"{units_done}/{units_total} {unit}; {counts[JobStatus.RUNNING]} running, "
                f"{counts[JobStatus.FAILED]} failed, {counts[JobStatus.CANCELLED]} cancelled")
        if line == self.last:
            return
        self.last = line
        self.stream.write(("\r" + line) if self.tty else (line + "\n"))
        self.stream.flush()

    def close(self) -> None:
        if self.tty and self.last:
            self.stream.write("\n")
            self.stream.flush()


def _problem_text(resp) -> str:
    try:
        body = resp.json()
    except ValueError:
        return f"HTTP {resp.status_code}: {resp.text[:500]}"
    detail = body.get("detail") if isinstance(body, dict) else None
    return f"HTTP {resp.status_code}: {detail or body}"


def submit(client, items: list[dict], *, batch_size: int, file_digest: str) -> list[dict]:
    """Post ``items`` in batches; return the created jobs in file order (``index``, ``id``, ``kind``, ``batch_id``)."""
    jobs: list[dict] = []
    for start in range(0, len(items), batch_size):
        chunk = items[start:start + batch_size]
        key = f"fairway-submit-{file_digest[:32]}-{start}-{len(chunk)}"
        resp = client.post("/v1/batches", json={"requests": chunk}, headers={"Idempotency-Key": key})
        if resp.status_code != 202:
            done = f" ({len(jobs)} requests before it were submitted)" if jobs else ""
            raise CLIError(f"batch starting at request {start} refused{done}: {_problem_text(resp)}")
        batch = resp.json()
        for j in batch["jobs"]:
            jobs.append({"index": start + j["index"], "id": j["id"], "kind": j["kind"], "batch_id": batch["id"]})
    return jobs


def collect(client, jobs: list[dict], out: Path, *, poll_s: float, timeout_s: float | None,
            bar: ProgressBar, sleep=time.sleep, clock=time.monotonic) -> dict[str, dict]:
    """Poll until every job finished (or the timeout); write each finished job to ``out``. Returns id -> state."""
    out.mkdir(parents=True, exist_ok=True)
    states: dict[str, dict] = {}
    written: set[str] = set()
    batch_ids = list(dict.fromkeys(j["batch_id"] for j in jobs))
    start = clock()
    while True:
        for bid in batch_ids:
            resp = client.get(f"/v1/batches/{bid}")
            if resp.status_code != 200:
                raise CLIError(f"batch {bid}: {_problem_text(resp)}")
            for j in resp.json()["jobs"]:
                states[j["id"]] = j
        current = [states[j["id"]] for j in jobs if j["id"] in states]
        bar.show(current)
        for j in jobs:
            state = states.get(j["id"])
            if state and state["status"] in TERMINAL and j["id"] not in written:
                full = client.get(f"{JOB_PATHS[j['kind']]}/{j['id']}")
                if full.status_code != 200:
                    raise CLIError(f"job {j['id']}: {_problem_text(full)}")
                (out / f"{j['index']:04d}-{j['id']}.json").write_text(json.dumps(full.json(), indent=2))
                states[j["id"]] = full.json()
                written.add(j["id"])
        if len(written) == len(jobs):
            return states
        if timeout_s is not None and clock() - start > timeout_s:
            return states
        sleep(poll_s)


#: Per-offset fields of a squat study that ``summary.json`` repeats (those the study has).
SQUAT_KEY_FIELDS = ("offset_m", "sinkage_max_m", "keel_clearance_m", "keel_clearance_corrected_m",
                    "allowable_speed_m_s", "allowable_speed_limited_by")
#: Fields of each limit line of a campaign that ``summary.json`` repeats.
CAMPAIGN_KEY_FIELDS = ("kg_m", "tz_s", "heading_deg", "hs_limit_m", "status", "limiting_criterion")
#: Fields of a transit plan's maximum draught that ``summary.json`` repeats.
TRANSIT_DRAUGHT_FIELDS = ("departure_utc", "max_draught_fore_m", "max_draught_aft_m", "settled")


def key_results(state: dict) -> dict | None:
    """The few numbers of a succeeded job's result that answer its question (None otherwise)."""
    result = state.get("result")
    if state.get("status") != JobStatus.SUCCEEDED or not isinstance(result, dict):
        return None
    if state.get("kind") == JobKind.TRANSIT_PLAN:
        md = result.get("max_draught")
        return {"n_departures": result.get("n_departures"), "n_go": result.get("n_go"),
                "windows": result.get("windows") or [],
                "max_draught": None if md is None else {k: md.get(k) for k in TRANSIT_DRAUGHT_FIELDS}}
    if state.get("kind") == JobKind.SEAKEEPING_CAMPAIGN:
        limits = (result.get("limits") or {}).get("limits") or []
        return {"n_realisations": result.get("n_realisations"),
                "limits": [{k: line.get(k) for k in CAMPAIGN_KEY_FIELDS} for line in limits]}
    offsets = [{k: r[k] for k in SQUAT_KEY_FIELDS if k in r} for r in result.get("offsets") or []]
    speeds = [r["allowable_speed_m_s"] for r in offsets if r.get("allowable_speed_m_s") is not None]
    return {"offsets": offsets, "min_allowable_speed_m_s": min(speeds) if speeds else None}


def write_summary(out: Path, jobs: list[dict], states: dict[str, dict]) -> list[dict]:
    rows = []
    for j in jobs:
        s = states.get(j["id"], {})
        rows.append({"index": j["index"], "id": j["id"], "kind": j["kind"], "batch_id": j["batch_id"],
                     "status": s.get("status", "unknown"), "error": s.get("error"), "results": key_results(s)})
    (out / "summary.json").write_text(json.dumps(rows, indent=2))
    return rows


def run(client, path: Path, out: Path, *, batch_size: int = 100, poll_s: float = 2.0,
        timeout_s: float | None = None, bar: ProgressBar | None = None, sleep=time.sleep) -> int:
    """The whole command against an httpx-like ``client`` (base URL and key set). Returns the exit code."""
    if batch_size < 1:
        raise CLIError("--batch-size: must be at least 1")
    if poll_s <= 0:
        raise CLIError("--poll-s: must be greater than 0")
    items = read_requests(path)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    bar = bar or ProgressBar()
    jobs = submit(client, items, batch_size=batch_size, file_digest=digest)
    print(f"submitted {len(jobs)} job(s) in {len({j['batch_id'] for j in jobs})} batch(es): "
          f"{', '.join(dict.fromkeys(j['batch_id'] for j in jobs))}", file=sys.stderr)
    try:
        states = collect(client, jobs, out, poll_s=poll_s, timeout_s=timeout_s, bar=bar, sleep=sleep)
    except KeyboardInterrupt:
        bar.close()
        print("interrupted: the jobs go on on the server; run the same command again to collect them",
              file=sys.stderr)
        return 1
    bar.close()
    rows = write_summary(out, jobs, states)
    ok = sum(r["status"] == JobStatus.SUCCEEDED for r in rows)
    print(f"{ok}/{len(rows)} succeeded; results in {out}")
    for r in rows:
        if r["status"] != JobStatus.SUCCEEDED:
            print(f"  request {r['index']} ({r['id']}): {r['status']}{': ' + r['error'] if r['error'] else ''}")
    return 0 if ok == len(rows) else 1


def _main(args: argparse.Namespace) -> int:
    import httpx  # noqa: PLC0415 heavy (httpx): kept out of `fairway --help`, which imports every command module

    if not args.key:
        raise CLIError("--key: an API key is required (or set FAIRWAY_API_KEY)")
    path = Path(args.file)
    out = Path(args.out) if args.out else path.with_suffix(".results")
    with httpx.Client(base_url=args.url.rstrip("/"), headers={"X-API-Key": args.key}, timeout=30.0) as client:
        try:
            return run(client, path, out, batch_size=args.batch_size, poll_s=args.poll_s, timeout_s=args.timeout_s)
        except httpx.HTTPError as exc:
            raise CLIError(f"{args.url}: {exc}") from None
