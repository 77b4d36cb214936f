"""``fairway serve``, ``fairway worker``, ``fairway db upgrade``: run the service.

``fairway serve`` is the whole service on one machine: it applies the
migrations, starts a real Celery worker as a child process (``fairway worker``
in its own process group, with its own reaper; restarted if it dies, see
:class:`WorkerSupervisor`), and runs the API (uvicorn) and
a reaper thread in this process (``--workers 0``: the API and reaper only;
``--api-processes N``: N API processes under uvicorn's supervisor). With no
``FAIRWAY_DATABASE_URL`` / ``FAIRWAY_BROKER_URL`` everything lives under
``FAIRWAY_HOME``: SQLite database, SQLite broker, SQLite result backend.
Ctrl-C or SIGTERM stops the API, then the worker (SIGQUIT: Celery's cold
shutdown, running tasks get ``FAIRWAY_SHUTDOWN_GRACE_S`` (3 s) to finish and otherwise
give their job back, queued again with the attempt not counted; a SIGKILL to
its process group if it has not exited after :data:`WORKER_STOP_TIMEOUT_S`).

``fairway worker`` alone follows Celery's signals: SIGTERM or a first Ctrl-C
waits for running jobs (warm shutdown), SIGQUIT or a second Ctrl-C gives
them back after ``FAIRWAY_SHUTDOWN_GRACE_S`` (3 s) (docker-compose stops workers with
SIGQUIT).

``fairway worker`` starts one worker (any machine that reaches the database and
the broker) with its reaper thread. ``fairway db upgrade`` applies the
migrations (docker-compose runs it before the API starts).
"""
from __future__ import annotations

import argparse
import ctypes
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from app.core.kinds import ACTIVE_STATUSES, JobStatus
from solvers.warmup import SEED_CANAL, SEED_MESH, SEED_OFFSETS_M, SEED_VESSEL, is_warm, warm

from . import CLIError

#: Seconds ``fairway serve`` waits for its worker to exit before SIGKILLing its process group.
WORKER_STOP_TIMEOUT_S = 10.0

#: CPU priority decrement (nice) of the worker ``fairway serve`` starts: jobs are CPU-bound and
#: would otherwise take the API's cores for whole time slices (latency of every request).
SERVE_WORKER_NICE = 10


def _int_at_least(minimum: int, maximum: int | None = None):
    """An argparse type: a whole number in ``minimum..maximum``."""

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
        if n < minimum or (maximum is not None and n > maximum):
            bound = f"{minimum}..{maximum}" if maximum is not None else f"at least {minimum}"
            raise argparse.ArgumentTypeError(f"must be {bound}, got {n}")
        return n

    return parse


def default_job_processes() -> int:
    return max(1, (os.cpu_count() or 2) // 2)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "serve", help="run the API and a job worker (embedded default: SQLite and a server-less broker)"
    )
    p.add_argument("--host", default="127.0.0.1", help="address the API listens on (default 127.0.0.1)")
    p.add_argument("--port", type=_int_at_least(1, 65535), default=8000, help="API port (default 8000)")
    p.add_argument(
        "--workers", type=_int_at_least(0), default=None,
        help="job worker processes, i.e. jobs run at once (default: half the CPU cores, at least 1); "
        "0 runs the API alone (workers started elsewhere with 'fairway worker')",
    )
    p.add_argument(
        "--api-processes", type=_int_at_least(1, 64), default=None,
        help="API processes sharing the port (uvicorn workers; default FAIRWAY_API_PROCESSES or 1): "
        "requests are served in parallel, one event loop per process",
    )
    p.set_defaults(func=cmd_serve)

    w = subparsers.add_parser("worker", help="run a job worker (and its reaper) against the configured broker")
    w.add_argument(
        "--concurrency", type=_int_at_least(1), default=None,
        help="job processes, i.e. jobs run at once (default: half the CPU cores, at least 1)",
    )
    w.add_argument("--loglevel", default="INFO", help="Celery log level (default INFO)")
    w.add_argument(
        "--nice", type=_int_at_least(0, 19), default=0,
        help="lower the worker's CPU priority by this much (0..19, default 0): on a machine shared with "
        "the API, jobs then yield the cores to requests ('fairway serve' starts its worker with "
        f"{SERVE_WORKER_NICE})",
    )
    w.add_argument(
        "--no-warm", action="store_true",
        help="take jobs at once, without compiling the squat kernels first (default: warm them, then take "
        "jobs, and warm the panelled-canal and seakeeping kernels in the background; see 'fairway warm')",
    )
    w.set_defaults(func=cmd_worker)

    st = subparsers.add_parser(
        "status", help="the worker processes (from their heartbeats in the database) and the jobs waiting; "
        "exit 1 when no worker is alive")
    st.set_defaults(func=cmd_status)

    d = subparsers.add_parser("db", help="database maintenance")
    dsub = d.add_subparsers(dest="db_command", metavar="DB_COMMAND")
    up = dsub.add_parser("upgrade", help="apply the database migrations (Alembic) up to the newest")
    up.set_defaults(func=cmd_db_upgrade)
    d.set_defaults(func=lambda args: d.print_help() or 2)


def _settings():
    from workers.config import load_worker_settings  # noqa: PLC0415 heavy (pydantic): kept out of `fairway --help`, which imports every command module

    try:
        return load_worker_settings()
    except ValueError as exc:  # pydantic ValidationError names the variable
        raise CLIError(f"bad FAIRWAY_* setting: {exc}") from None


#: ``fairway serve`` / ``fairway worker`` refuse to start with less free space under FAIRWAY_HOME
MIN_FREE_BYTES = 16 * 2**20


def check_home(home: Path) -> None:
    """FAIRWAY_HOME must be a folder we can write to, with room: else a CLIError (exit 2) at start,
    instead of a traceback or a database that fails half-way through a write."""
    try:
        home.mkdir(parents=True, exist_ok=True)
        probe = home / f".write-probe-{os.getpid()}"
        try:
            with open(probe, "wb") as fh:
                fh.write(b"\0" * 65536)
                fh.flush()
                os.fsync(fh.fileno())
        finally:
            probe.unlink(missing_ok=True)
    except OSError as exc:
        raise CLIError(f"FAIRWAY_HOME {home} is not writable ({exc.strerror or exc}); "
                       "the database, broker and uploaded meshes live there: "
                       "point FAIRWAY_HOME at a writable folder") from None
    free = shutil.disk_usage(home).free
    if free < MIN_FREE_BYTES:
        raise CLIError(f"FAIRWAY_HOME {home}: only {free / 2**20:.1f} MiB free, need at least "
                       f"{MIN_FREE_BYTES // 2**20} MiB; free some space or point FAIRWAY_HOME elsewhere")


def _upgrade_or_explain(url: str) -> None:
    """Migrate; a database that cannot be opened or written is a CLIError naming it, not a traceback."""
    from sqlalchemy.exc import OperationalError  # noqa: PLC0415 heavy (sqlalchemy): kept out of `fairway --help`, which imports every command module

    from app.migrate import upgrade  # noqa: PLC0415 heavy (pydantic): kept out of `fairway --help`, which imports every command module

    try:
        upgrade(url)
    except OperationalError as exc:
        raise CLIError(f"database {_redact(url)} cannot be migrated: {exc.orig}") from None


def cmd_db_upgrade(args) -> int:
    from app.migrate import upgrade  # noqa: PLC0415 heavy (pydantic): kept out of `fairway --help`, which imports every command module

    settings = _settings()
    upgrade(settings.database_url_resolved)
    print(f"database at head: {_redact(settings.database_url_resolved)}")
    return 0


def _redact(url: str) -> str:
    from sqlalchemy.engine import make_url  # noqa: PLC0415 heavy (sqlalchemy): kept out of `fairway --help`, which imports every command module

    return make_url(url).render_as_string(hide_password=True)


def cmd_status(args) -> int:
    """Print the census and every worker process row, and the queued / running jobs."""
    from sqlalchemy import func, select  # noqa: PLC0415 heavy (sqlalchemy): kept out of `fairway --help`, which imports every command module

    from app.core.census import census  # noqa: PLC0415 heavy (pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module
    from app.core.db import database  # noqa: PLC0415 heavy (pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module
    from app.core.models import Job  # noqa: PLC0415 heavy (sqlalchemy): kept out of `fairway --help`, which imports every command module
    from workers.liveness import processes  # noqa: PLC0415 heavy (pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module

    settings = _settings()
    db = database(settings)
    c = census(db, settings.queue, settings.heartbeat_timeout_s)
    with db.engine.connect() as conn:
        jobs = dict(conn.execute(select(Job.status, func.count()).where(Job.status.in_(ACTIVE_STATUSES))
                                 .group_by(Job.status)).all())
    print(f"workers: {c.status}: {c.alive} alive on queue {settings.queue!r} "
          f"({c.busy} busy, {c.idle} idle, {c.warming} warming up)")
    print(f"jobs: {jobs.get(JobStatus.QUEUED, 0)} queued, {jobs.get(JobStatus.RUNNING, 0)} running")
    for r in processes(db, settings.heartbeat_timeout_s):
        life = "alive" if r["alive"] else "dead "
        job = f" job {r['job_id']}" if r["job_id"] else ""
        print(f"  {life} {r['name']:<32} {r['queue']:<12} {r['state']:<8}{job}  "
              f"last beat {r['beat_age_s']:.0f} s ago")
    return 0 if c.alive else 1


def cmd_worker(args) -> int:
    """Run a Celery worker in this process, with a reaper thread."""
    settings = _settings()
    check_home(settings.home)
    from workers.celery_app import QUEUE, app  # noqa: PLC0415 heavy (celery, pydantic): kept out of `fairway --help`, which imports every command module
    from workers.reaper import Reaper  # noqa: PLC0415 heavy (pydantic): kept out of `fairway --help`, which imports every command module

    concurrency = args.concurrency or default_job_processes()
    if args.nice:
        os.nice(args.nice)  # the pool processes inherit it
    app.conf.worker_soft_shutdown_timeout = settings.shutdown_grace_s
    reaper = Reaper(settings).start()
    background = None
    starting = _starting_row(settings)
    if not args.no_warm:
        from workers.celery_app import PRELOAD_ENV  # noqa: PLC0415 heavy (celery, pydantic): kept out of `fairway --help`, which imports every command module

        warm_before_jobs()
        os.environ[PRELOAD_ENV] = "1"  # the pool processes (spawned after this) load the kernels at start
        later = [g for g in WARM_LATER if not is_warm(g)]
        background = _start_background_warm(later) if later else None
    try:
        app.worker_main([
            "worker",
            f"--loglevel={args.loglevel}",
            f"--concurrency={concurrency}",
            "--pool=prefork",
            f"--queues={QUEUE}",
            f"--hostname=fairway-{os.getpid()}@%h",
            "--without-gossip",
            "--without-mingle",
        ])
    finally:
        reaper.stop()
        starting.stop()
        if background is not None and background.poll() is None:
            background.kill()
    return 0


#: Groups of ``fairway warm`` a worker compiles before it takes jobs, and after (in the background).
WARM_FIRST = ("squat",)
WARM_LATER = ("panelled", "seakeeping")


def _starting_row(settings):
    """This process's ``workers`` row, ``warming`` from its start (imports, warm-up, pool start) until
    Celery says the worker is ready and a pool process has its own row (``stop_when_replaced``)."""
    from celery.signals import worker_ready  # noqa: PLC0415 heavy (celery): kept out of `fairway --help`, which imports every command module

    from app.core.db import database  # noqa: PLC0415 heavy (pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module
    from workers.liveness import WorkerBeat  # noqa: PLC0415 heavy (pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module
    from workers.runner import worker_name  # noqa: PLC0415 heavy (pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module

    beat = WorkerBeat(database(settings), worker_name(), settings.queue, settings.heartbeat_interval_s,
                      state="warming").start()
    worker_ready.connect(lambda **_kw: beat.stop_when_replaced(), weak=False)
    return beat


def warm_before_jobs() -> None:
    """Compile the squat kernels before the pool takes jobs (two processes side by side; the worker's row
    says ``warming`` meanwhile: ``/healthz`` warming up); nothing when the cache is warm already."""
    if all(is_warm(g) for g in WARM_FIRST):  # the pool processes load them from the cache as they start
        return
    t = time.perf_counter()
    try:
        warm(WARM_FIRST, jobs=2, log=lambda msg: print(f"fairway worker: warm-up: {msg}", file=sys.stderr, flush=True))
    except Exception as exc:  # a failing warm-up must not keep the worker from taking jobs
        print(f"fairway worker: warm-up failed ({type(exc).__name__}: {exc}); taking jobs anyway",
              file=sys.stderr, flush=True)
    print(f"fairway worker: squat kernels ready in {time.perf_counter() - t:.1f} s", file=sys.stderr, flush=True)


def _start_background_warm(groups: list[str]) -> subprocess.Popen:
    """``fairway warm`` of ``groups``, one process, dying with this worker."""
    code = "import sys; from app.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.Popen([sys.executable, "-c", code, "warm", "--only", ",".join(groups), "--jobs", "1"],
                            preexec_fn=_die_with_parent)


def _start_worker(concurrency: int) -> subprocess.Popen:
    """``fairway worker`` as a child process in its own process group (same environment)."""
    code = "import sys; from app.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.Popen(
        [sys.executable, "-c", code, "worker", f"--concurrency={concurrency}", f"--nice={SERVE_WORKER_NICE}"],
        start_new_session=True,
        preexec_fn=_die_with_parent,
    )


def _die_with_parent() -> None:  # pragma: no cover - runs in the child before exec
    """Linux: the worker gets SIGQUIT (cold shutdown) if ``fairway serve`` dies without stopping it."""
    try:
        PR_SET_PDEATHSIG = 1
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGQUIT)
    except (OSError, AttributeError):
        pass


def stop_process_group(proc: subprocess.Popen, timeout_s: float = WORKER_STOP_TIMEOUT_S) -> int | None:
    """Stop a ``fairway worker``: SIGQUIT (Celery's cold shutdown: running tasks get
    ``FAIRWAY_SHUTDOWN_GRACE_S`` (3 s) to finish, then give their jobs back), SIGKILL its group if it lingers."""
    if proc.poll() is None:
        try:
            proc.send_signal(signal.SIGQUIT)
            proc.wait(timeout_s)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # pool processes left behind, if any
    except (ProcessLookupError, PermissionError):
        pass
    try:
        return proc.wait(5)
    except subprocess.TimeoutExpired:  # pragma: no cover - unkillable
        return None


#: Pauses before restarting a worker that died soon after its start (:data:`QUICK_DEATH_S`), s.
RESTART_PAUSES_S = (1.0, 2.0, 5.0, 10.0, 30.0)
#: A worker that lived less than this counts as dying quickly (the pauses grow), s.
QUICK_DEATH_S = 60.0


class WorkerSupervisor:
    """Keeps ``fairway serve``'s worker running: a thread that restarts it when it exits.

    A worker that died (SIGKILL, OOM killer, a crash) has its process group
    killed (pool processes it left behind stop beating and give up their jobs'
    leases: the reaper re-queues those) and a new one is started at once; one
    that keeps dying within :data:`QUICK_DEATH_S` is restarted after growing
    pauses (:data:`RESTART_PAUSES_S`).
    """

    def __init__(self, start, poll_s: float = 0.5):
        self._start, self._poll_s, self._clock = start, poll_s, time.monotonic
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self.proc = start()
        self._started = self._clock()
        self.restarts = 0
        self._thread = threading.Thread(target=self._run, name="fairway-worker-supervisor", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        quick = 0
        while not self._stop.wait(self._poll_s):
            rc = self.proc.poll()
            if rc is None:
                continue
            lived_s = self._clock() - self._started
            quick = quick + 1 if lived_s < QUICK_DEATH_S else 0
            pause_s = RESTART_PAUSES_S[min(quick - 2, len(RESTART_PAUSES_S) - 1)] if quick >= 2 else 0.0
            print(f"fairway serve: worker (pid {self.proc.pid}) exited with {rc} after {lived_s:.0f} s; "
                  f"restarting it in {pause_s:g} s", file=sys.stderr, flush=True)
            stop_process_group(self.proc, 0)  # its pool processes, if any are left
            if self._stop.wait(pause_s):
                return
            with self._lock:
                if self._stop.is_set():
                    return
                self.proc = self._start()
                self._started = self._clock()
                self.restarts += 1

    def stop(self) -> int | None:
        """Stop supervising, then stop the worker (:func:`stop_process_group`); its exit code."""
        self._stop.set()
        self._thread.join(10)
        with self._lock:
            return stop_process_group(self.proc)


def _warm_api_checks() -> None:
    """The API checks a squat study's vessel and canal with the solver (``app.core.vessels.squat_solver_checks``):
    compile those hull kernels now, in a thread, rather than in the first submission (47.6 s on a fresh
    install, docs/performance.md). From the cache: about a second."""
    def run() -> None:
        try:
            from solvers.squat.study import prepare  # noqa: PLC0415 heavy (numba, numpy, scipy): kept out of `fairway --help`, which imports every command module

            prepare(SEED_VESSEL, dict(SEED_CANAL), list(SEED_OFFSETS_M), 1.0, 5.0, 2.0, SEED_MESH)
        except Exception as exc:  # the first request then compiles them, as before
            print(f"fairway serve: API warm-up failed: {exc}", file=sys.stderr, flush=True)

    threading.Thread(target=run, name="fairway-api-warm", daemon=True).start()


def _serve_api(app, args, n_api: int, stop_requested) -> bool:
    """Run the API until asked to stop; False if it could not start.

    One process: uvicorn's server in this process (``app`` as built). Several:
    uvicorn's supervisor binds the port once and runs ``n_api`` child processes
    (spawned, each builds the app from the same ``FAIRWAY_*`` environment with
    ``app.main:create_app``) accepting on it; it restarts a child that dies, and
    stops them all on SIGINT/SIGTERM.
    """
    import uvicorn  # noqa: PLC0415 heavy (uvicorn): kept out of `fairway --help`, which imports every command module

    if n_api == 1:
        server = uvicorn.Server(uvicorn.Config(app, host=args.host, port=args.port, log_level="info"))
        stop_requested.append(lambda: setattr(server, "should_exit", True))
        try:
            server.run()
        except SystemExit:  # uvicorn exits when it cannot bind (it logged why)
            return False
        return server.started
    from uvicorn.supervisors import Multiprocess  # noqa: PLC0415 heavy (uvicorn): kept out of `fairway --help`, which imports every command module

    config = uvicorn.Config("app.main:create_app", factory=True, host=args.host, port=args.port,
                            workers=n_api, log_level="info")
    try:
        sock = config.bind_socket()
    except SystemExit:  # uvicorn logged why (address in use, ...)
        return False
    try:
        Multiprocess(config, sockets=[sock]).run()
    finally:
        sock.close()
    return True


def cmd_serve(args) -> int:
    settings = _settings()
    check_home(settings.home)
    from app.main import create_app  # noqa: PLC0415 heavy (fastapi, pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module
    from workers.reaper import Reaper  # noqa: PLC0415 heavy (pydantic): kept out of `fairway --help`, which imports every command module

    _upgrade_or_explain(settings.database_url_resolved)
    n_api = args.api_processes or settings.api_processes
    app = create_app(settings) if n_api == 1 else None
    if app is not None:
        _warm_api_checks()
    n = default_job_processes() if args.workers is None else args.workers
    worker = WorkerSupervisor(lambda: _start_worker(n)) if n > 0 else None
    reaper = Reaper(settings).start()
    # uvicorn handles SIGINT/SIGTERM while it runs (one process: the server,
    # then it restores the handlers it found and re-raises the signal; several:
    # the supervisor). These handlers, in force before and after uvicorn's,
    # only ask the API to exit, so a signal arriving at any time ends in the
    # worker being stopped below.
    stop_requested: list = []
    stopping = []

    def _stop(_signum, _frame) -> None:
        stopping.append(True)
        for stop in stop_requested:
            stop()

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _stop)
    started = False
    try:
        if not stopping:
            started = _serve_api(app, args, n_api, stop_requested)
    finally:
        reaper.stop()
        if worker is not None:
            rc = worker.stop()
            print(f"fairway serve: worker stopped (exit {rc})", file=sys.stderr)
    if not started and not stopping:
        raise CLIError(f"the API could not start on {args.host}:{args.port}")
    return 0
