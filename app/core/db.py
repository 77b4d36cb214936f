"""Database engine and sessions, built from the settings.

``database(settings)`` returns a :class:`Database` (engine + session factory),
one per URL per process. SQLite gets the pragmas a multi-process service needs
(foreign keys on, WAL journal, a busy timeout) so that the API and a worker
can write the same file.

Workers use::

    from app.core.db import session_scope
    with session_scope() as session:   # settings from the environment
        ...                            # committed on exit, rolled back on error
"""
from __future__ import annotations

import threading
from collections.abc import Iterator, Set
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sqlalchemy import Connection, Table, create_engine, event
from sqlalchemy.dialects import postgresql, sqlite
from sqlalchemy.engine import Engine, make_url
from sqlalchemy.orm import Session, sessionmaker

from .settings import Settings, load_settings

SQLITE_BUSY_TIMEOUT_MS = 30_000

#: the field ``Database.sessionmaker`` hides the class inside the dataclass body
SessionFactory = sessionmaker[Session]


@dataclass(frozen=True)
class Database:
    url: str
    engine: Engine
    sessionmaker: SessionFactory
    #: sessions on autocommit connections (same pool): for reads only, see :meth:`read_session`
    read_sessionmaker: SessionFactory | None = None

    def session(self) -> Session:
        return self.sessionmaker()

    def read_session(self) -> Session:
        """A session for a request that only reads, on an autocommit connection: each statement
        is its own transaction, so no ``BEGIN`` before the first query and no ``ROLLBACK`` when the
        connection goes back to the pool (two round trips fewer on PostgreSQL). Never write with it
        (each flushed statement would commit on its own); a read that needs one snapshot must be a
        single statement."""
        return (self.read_sessionmaker or self.sessionmaker)()


def make_engine(url: str) -> Engine:
    """An engine for ``url``; for SQLite, create the folder and set the pragmas."""
    u = make_url(url)
    if u.get_backend_name() == "sqlite":
        if u.database and u.database != ":memory:":
            Path(u.database).expanduser().parent.mkdir(parents=True, exist_ok=True)
        engine = create_engine(
            url,
            connect_args={"check_same_thread": False, "timeout": SQLITE_BUSY_TIMEOUT_MS / 1000},
        )

        @event.listens_for(engine, "connect")
        def _sqlite_pragmas(dbapi_conn, _record):  # pragma: no cover - trivial
            cur = dbapi_conn.cursor()
            cur.execute("PRAGMA foreign_keys=ON")
            cur.execute("PRAGMA journal_mode=WAL")
            cur.execute(f"PRAGMA busy_timeout={SQLITE_BUSY_TIMEOUT_MS}")
            cur.close()

        return engine
    return create_engine(url, pool_pre_ping=True)


_lock = threading.Lock()
_databases: dict[str, Database] = {}


def database(settings: Settings | None = None) -> Database:
    """The process-wide :class:`Database` for the settings' URL."""
    url = (settings or load_settings()).database_url_resolved
    with _lock:
        db = _databases.get(url)
        if db is None:
            engine = make_engine(url)
            db = Database(url, engine, sessionmaker(engine, expire_on_commit=False),
                          sessionmaker(engine.execution_options(isolation_level="AUTOCOMMIT"),
                                       expire_on_commit=False))
            _databases[url] = db
        return db


def dispose_all() -> None:
    """Close every cached engine (tests, forked workers)."""
    with _lock:
        for db in _databases.values():
            db.engine.dispose()
        _databases.clear()


def upsert(conn: Connection, table: Table, values: dict[str, Any], keys: list[str],
           keep: Set[str] = frozenset()) -> None:
    """INSERT ... ON CONFLICT (keys) DO UPDATE on SQLite and PostgreSQL; columns in ``keep``
    keep their stored value on conflict."""
    name = conn.dialect.name
    stmt: postgresql.Insert | sqlite.Insert
    if name == "postgresql":
        stmt = postgresql.insert(table).values(**values)
    elif name == "sqlite":
        stmt = sqlite.insert(table).values(**values)
    else:  # pragma: no cover - other databases are not supported
        raise RuntimeError(f"no upsert for database {name!r}")
    stmt = stmt.on_conflict_do_update(
        index_elements=[table.c[k] for k in keys],
        set_={k: stmt.excluded[k] for k in values if k not in keys and k not in keep})
    conn.execute(stmt)


@contextmanager
def session_scope(settings: Settings | None = None) -> Iterator[Session]:
    """A session committed on success and rolled back on error."""
    session = database(settings).session()
    try:
        yield session
        session.commit()
    except BaseException:
        session.rollback()
        raise
    finally:
        session.close()
