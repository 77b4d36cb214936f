"""The job kinds and statuses: one registry, the API's literals, the workers' tasks and the layers."""
from __future__ import annotations

import subprocess
import sys
from typing import get_args

from app.core.kinds import ACTIVE_STATUSES, KINDS, TERMINAL_STATUSES, JobKind, JobStatus


def test_the_api_literals_are_the_enums():
    from app.schemas import common

    assert list(get_args(common.JobKind)) == [k.value for k in JobKind]
    assert list(get_args(common.JobStatus)) == [s.value for s in JobStatus]


def test_every_kind_has_a_task_the_workers_register():
    assert set(KINDS) == set(JobKind)
    assert all(KINDS[k].kind is k for k in JobKind)
    # in a child: the workers' tasks are shared, importing them here would add them to every later
    # Celery app of this process (test_workers.py's stand-in apps)
    code = ("import sys, workers.tasks; from workers.celery_app import app; from app.core.kinds import KINDS; "
            "missing = [s.task for s in KINDS.values() if s.task not in app.tasks]; print(missing); "
            "sys.exit(1 if missing else 0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_statuses_split_into_active_and_terminal():
    assert sorted(ACTIVE_STATUSES + TERMINAL_STATUSES) == sorted(JobStatus)
    assert JobStatus.QUEUED == "queued" and "cancelled" in TERMINAL_STATUSES


def test_workers_and_dispatch_import_no_web_framework():
    code = ("import sys, workers.tasks, workers.squat, workers.seakeeping, workers.transit, app.core.dispatch; "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('fastapi', 'starlette') "
            "or m.startswith(('app.api', 'app.schemas', 'app.problems'))]; print(bad); sys.exit(1 if bad else 0)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
