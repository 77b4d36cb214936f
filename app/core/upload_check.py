"""Checking an uploaded mesh vessel in a child process, with a memory and a time limit.

Reading, cleaning (welding sorts every vertex) and the hydrostatics of a large
mesh hold the GIL for seconds (a 680k-facet STL: 27 s, the longest hold
7.8 s, on the shared 2-core machine), which would stall the API's event loop,
and their memory would stay in the API process. So an upload is checked by
:func:`check_vessel` in one child process per API process (started on the
first upload, then reused; spawned, never forked from the threaded server),
its address space limited to :data:`MEMORY_BYTES` and each check to
:data:`TIME_S`; a child over either is killed and the upload refused (422 on
``mesh``). Uploads are checked one at a time per API process. The app starts
the child when it is created (:func:`warm`: imports and the compiled
kernels' caches, 2-20 s on the shared machine) so the first upload does not
wait for it.
"""
from __future__ import annotations

import ctypes
import logging
import multiprocessing
import resource
import signal
import tempfile
import threading
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeout
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from solvers.errors import InputError, LimitError
from solvers.hull.analytic import box_barge
from solvers.hull.formats import write_mesh
from solvers.hull.vessel import load_vessel

from .jsonable import compute_hydrostatics

log = logging.getLogger("fairway.api")

#: Address space of the checking process, bytes: a 2M-facet mesh (the reader's limit) needs about 2 GiB.
MEMORY_BYTES = 4 * 2**30
#: Longest check of one upload, s.
TIME_S = 300.0

_pool: ProcessPoolExecutor | None = None
_lock = threading.Lock()


def _child_setup(limit: int) -> None:
    """In the child: the address-space limit, and (Linux) die with the API process rather than linger."""
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the pool's own shutdown still ends it
        pass


def _check_in_child(definition: dict[str, Any]) -> tuple:
    """In the child: load the vessel and its hydrostatics; plain tuples back (exceptions do not pickle)."""
    try:
        loaded = load_vessel(definition)
        return ("ok", compute_hydrostatics(loaded), getattr(loaded, "name", None))
    except LimitError as exc:
        return ("limit", exc.field, exc.rule)
    except InputError as exc:
        return ("input", exc.field, exc.rule)
    except (MemoryError, ImportError, OSError):  # under the address-space limit, imports fail to map too
        return ("memory",)


def _warm_in_child() -> bool:
    """In the child: import the readers and load a small mesh vessel once (numba's cached kernels)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = write_mesh(box_barge(100.0, 20.0, 10.0, 10, 4, 4), Path(tmp) / "warm.stl")
        out = _check_in_child({"name": "warm", "lpp_m": 100.0, "beam_m": 20.0, "draft_m": 5.0, "depth_m": 10.0,
                               "hull": {"mesh": str(path)}})
    return out[0] == "ok"


def warm():
    """Start the checking process in the background; returns the future of its warm-up."""
    return _executor().submit(_warm_in_child)


def _executor() -> ProcessPoolExecutor:
    global _pool
    with _lock:
        if _pool is None:
            _pool = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                                        initializer=_child_setup, initargs=(MEMORY_BYTES,))
        return _pool


def reset() -> None:
    """Kill the checking process (if any); the next upload starts a new one."""
    global _pool
    with _lock:
        pool, _pool = _pool, None
    if pool is not None:
        for proc in list((getattr(pool, "_processes", None) or {}).values()):
            proc.kill()
        pool.shutdown(wait=False, cancel_futures=True)


def check_vessel(definition: dict[str, Any]) -> tuple[dict[str, Any], str | None]:
    """(hydrostatics, the loaded vessel's name) of a definition whose ``hull.mesh`` is the staged
    upload's path; InputError / LimitError as the library raises them; 422 on ``mesh`` over a limit."""
    try:
        out = _executor().submit(_check_in_child, definition).result(timeout=TIME_S)
    except FutureTimeout:
        reset()
        raise InputError("mesh", f"checking the mesh took longer than {TIME_S:g} s; "
                         "send a coarser mesh") from None
    except BrokenProcessPool:
        log.warning("the mesh-checking process died (memory limit %d bytes?)", MEMORY_BYTES)
        reset()
        out = ("memory",)
    if out[0] == "ok":
        return out[1], out[2]
    if out[0] == "memory":
        reset()  # a MemoryError may leave the child's heap fragmented: start afresh
        raise InputError("mesh", f"checking the mesh needs more than the {MEMORY_BYTES / 2**30:g} GiB "
                         "of memory allowed; send a coarser mesh")
    raise (LimitError if out[0] == "limit" else InputError)(out[1], out[2])
