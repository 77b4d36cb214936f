"""SQLAlchemy ORM models: every table of the service (API and workers).

Timestamps are UTC (:class:`UTCDateTime`); ids are uuid4 hex strings (32
characters) unless stated. Each class says what its table holds; the job row
is the job's authority (``workers/jobstate.py``); ``migrations/`` builds the
same schema (``tests/service/test_migrations.py`` compares them).

Status transitions (workers): queued -> running -> succeeded | failed;
running -> queued (retry, attempts < max_attempts); queued | running ->
cancelled (API). A worker must never overwrite ``cancelled``.
"""
from __future__ import annotations

import uuid
from datetime import UTC, datetime
from typing import Any, ClassVar

from sqlalchemy import (
    JSON,
    Boolean,
    CheckConstraint,
    DateTime,
    Float,
    ForeignKey,
    Index,
    Integer,
    MetaData,
    String,
    Table,
    Text,
    UniqueConstraint,
)
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column, relationship
from sqlalchemy.types import TypeDecorator

from .kinds import JobKind, JobStatus

NAMING_CONVENTION = {
    "ix": "ix_%(table_name)s_%(column_0_N_name)s",
    "uq": "uq_%(table_name)s_%(column_0_N_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}


def _sql_list(values) -> str:
    """``'a', 'b'``: the values of an enum as an SQL list (the CHECK constraints on ``jobs``)."""
    return ", ".join(f"'{v.value}'" for v in values)


def utcnow() -> datetime:
    return datetime.now(UTC)


def new_id() -> str:
    return uuid.uuid4().hex


class UTCDateTime(TypeDecorator):
    """A timezone-aware UTC datetime on every backend (SQLite stores naive UTC)."""

    impl = DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value, dialect):
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("naive datetime given to a UTC column")
        value = value.astimezone(UTC)
        if dialect.name == "sqlite":
            value = value.replace(tzinfo=None)
        return value

    def process_result_value(self, value, dialect):
        if value is None:
            return None
        if value.tzinfo is None:
            return value.replace(tzinfo=UTC)
        return value.astimezone(UTC)


class Base(DeclarativeBase):
    # Every model here is mapped to a Table (none to a subquery or join), so Model.__table__
    # takes DML (update(), delete(), .insert()) as SQLAlchemy's FromClause annotation does not.
    __table__: ClassVar[Table]
    metadata = MetaData(naming_convention=NAMING_CONVENTION)
    type_annotation_map = {dict[str, Any]: JSON, list[Any]: JSON}


ID = String(32)


class Organisation(Base):
    """A customer: its keys, vessels and jobs are its own."""

    __tablename__ = "organisations"

    id: Mapped[str] = mapped_column(ID, primary_key=True, default=new_id)
    name: Mapped[str] = mapped_column(String(200), unique=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)

    api_keys: Mapped[list[ApiKey]] = relationship(back_populates="organisation")


class ApiKey(Base):
    """An API key as ``prefix`` (its first 12 characters, shown in listings) and the sha256 of the
    whole key, never the key itself; ``revoked_at`` is null while it is valid."""

    __tablename__ = "api_keys"

    id: Mapped[str] = mapped_column(ID, primary_key=True, default=new_id)
    org_id: Mapped[str] = mapped_column(ForeignKey("organisations.id", ondelete="CASCADE"), index=True)
    prefix: Mapped[str] = mapped_column(String(16), unique=True)
    key_hash: Mapped[str] = mapped_column(String(64))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    revoked_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)

    organisation: Mapped[Organisation] = relationship(back_populates="api_keys")


class Vessel(Base):
    """An uploaded vessel: its definition (an uploaded mesh referenced by ``mesh_sha256``, never by a
    path) and its hydrostatics as the API answered them."""

    __tablename__ = "vessels"

    id: Mapped[str] = mapped_column(ID, primary_key=True, default=new_id)
    org_id: Mapped[str] = mapped_column(ForeignKey("organisations.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(200))
    definition: Mapped[dict[str, Any]] = mapped_column(JSON)
    hydrostatics: Mapped[dict[str, Any]] = mapped_column(JSON)
    mesh_sha256: Mapped[str | None] = mapped_column(String(64), nullable=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)

    __table_args__ = (Index(None, "org_id", "created_at", "id"),)


class Batch(Base):
    """Jobs submitted together (``POST /v1/batches``, ``fairway submit``): ``size`` jobs, each with its
    ``batch_index``."""

    __tablename__ = "batches"

    id: Mapped[str] = mapped_column(ID, primary_key=True, default=new_id)
    org_id: Mapped[str] = mapped_column(ForeignKey("organisations.id", ondelete="CASCADE"), index=True)
    size: Mapped[int] = mapped_column(Integer)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)

    jobs: Mapped[list[Job]] = relationship(back_populates="batch", order_by="Job.batch_index")


class Job(Base):
    """A squat study, seakeeping campaign or transit plan (:class:`~app.core.kinds.JobKind`) run by
    a worker. ``request`` is the validated request (vessel resolved); ``progress_done`` of
    ``progress_total`` counts the kind's units of work; ``worker`` and ``heartbeat_at`` are the
    lease; ``result`` is the solver's summary on success; ``waiting_since`` is set while no task
    holds a running campaign (all its realisations queued)."""

    __tablename__ = "jobs"

    id: Mapped[str] = mapped_column(ID, primary_key=True, default=new_id)
    org_id: Mapped[str] = mapped_column(ForeignKey("organisations.id", ondelete="CASCADE"))
    kind: Mapped[str] = mapped_column(String(32))
    status: Mapped[str] = mapped_column(String(16), default=JobStatus.QUEUED)
    request: Mapped[dict[str, Any]] = mapped_column(JSON)
    progress_done: Mapped[int] = mapped_column(Integer, default=0)
    progress_total: Mapped[int] = mapped_column(Integer, default=0)
    attempts: Mapped[int] = mapped_column(Integer, default=0)
    max_attempts: Mapped[int] = mapped_column(Integer, default=3)
    error: Mapped[str | None] = mapped_column(Text, nullable=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    started_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    finished_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    heartbeat_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    worker: Mapped[str | None] = mapped_column(Text, nullable=True)
    batch_id: Mapped[str | None] = mapped_column(
        ForeignKey("batches.id", ondelete="SET NULL"), nullable=True, index=True
    )
    batch_index: Mapped[int | None] = mapped_column(Integer, nullable=True)
    celery_task_id: Mapped[str | None] = mapped_column(Text, nullable=True)
    time_limit_s: Mapped[int] = mapped_column(Integer)
    result: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    waiting_since: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)

    batch: Mapped[Batch | None] = relationship(back_populates="jobs")
    offset_results: Mapped[list[SquatOffsetResult]] = relationship(
        order_by="SquatOffsetResult.offset_index", cascade="all, delete-orphan", passive_deletes=True
    )

    __table_args__ = (
        CheckConstraint(f"kind IN ({_sql_list(JobKind)})", name="kind"),
        CheckConstraint(f"status IN ({_sql_list(JobStatus)})", name="status"),
        # keyset pagination of an organisation's jobs of one kind, newest first
        Index(None, "org_id", "kind", "created_at", "id"),
        # the reaper's scan of queued/running jobs
        Index(None, "status", "heartbeat_at"),
    )

    @classmethod
    def queued(cls, org_id: str, kind: str, request: dict, progress_total: int, max_attempts: int,
               time_limit_s: int) -> Job:
        """A new job waiting for a worker: nothing done of ``progress_total``, no attempt yet."""
        return cls(org_id=org_id, kind=kind, status=JobStatus.QUEUED, request=request, progress_done=0,
                   progress_total=progress_total, attempts=0, max_attempts=max_attempts,
                   time_limit_s=time_limit_s, created_at=utcnow())


WORKER_STATES = ("warming", "idle", "busy")


class WorkerProcess(Base):
    """One worker pool process (``host:pid``, the name its leases carry) and its heartbeat; a row
    whose ``beat_at`` is older than ``FAIRWAY_HEARTBEAT_TIMEOUT_S`` is a dead process
    (``workers/liveness.py``)."""

    __tablename__ = "workers"

    name: Mapped[str] = mapped_column(String(255), primary_key=True)
    queue: Mapped[str] = mapped_column(String(100))
    host: Mapped[str] = mapped_column(String(255))
    pid: Mapped[int] = mapped_column(Integer)
    state: Mapped[str] = mapped_column(String(16))
    job_id: Mapped[str | None] = mapped_column(ID, nullable=True)
    started_at: Mapped[datetime] = mapped_column(UTCDateTime())
    state_since: Mapped[datetime] = mapped_column(UTCDateTime())
    beat_at: Mapped[datetime] = mapped_column(UTCDateTime())

    __table_args__ = (
        CheckConstraint("state IN ('warming', 'idle', 'busy')", name="state"),
        Index(None, "queue", "beat_at"),
    )


class SquatOffsetResult(Base):
    """One offset's result of a squat study (an element of ``run_squat_study(...)["results"]``), keyed
    by its position so that a re-run rewrites it."""

    __tablename__ = "squat_offset_results"

    job_id: Mapped[str] = mapped_column(ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    offset_index: Mapped[int] = mapped_column(Integer, primary_key=True)
    offset_m: Mapped[float] = mapped_column(Float)
    payload: Mapped[dict[str, Any]] = mapped_column(JSON)


class CampaignRealisation(Base):
    """One realisation's record (``run_campaign_realisation``) and the ``seed`` that reproduces it;
    keyed so that a re-run after a lost worker replaces the row, never adds one."""

    __tablename__ = "campaign_realisations"

    job_id: Mapped[str] = mapped_column(ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    cell_index: Mapped[int] = mapped_column(Integer, primary_key=True)
    realisation_index: Mapped[int] = mapped_column(Integer, primary_key=True)
    seed: Mapped[Any] = mapped_column(JSON)
    record: Mapped[dict[str, Any]] = mapped_column(JSON)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)


class CampaignCell(Base):
    """A campaign cell's summary (``solvers.stats.campaign.summarise_cell``), written by the
    aggregator, with the cell's coordinates for the API's filters."""

    __tablename__ = "campaign_cells"

    job_id: Mapped[str] = mapped_column(ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    cell_index: Mapped[int] = mapped_column(Integer, primary_key=True)
    kg_m: Mapped[float] = mapped_column(Float)
    hs_m: Mapped[float] = mapped_column(Float)
    tz_s: Mapped[float] = mapped_column(Float)
    heading_deg: Mapped[float] = mapped_column(Float)
    summary: Mapped[dict[str, Any]] = mapped_column(JSON)


class TransitDeparture(Base):
    """One departure of a transit plan (an element of ``plan_transit(...)["departures"]``); ``go`` for
    the API's filter; a re-run replaces the rows."""

    __tablename__ = "transit_departures"

    job_id: Mapped[str] = mapped_column(ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    departure_index: Mapped[int] = mapped_column(Integer, primary_key=True)
    go: Mapped[bool] = mapped_column(Boolean)
    payload: Mapped[dict[str, Any]] = mapped_column(JSON)


class PlotDatum(Base):
    """What a figure needs beyond the results (the names below), bounded by its writer
    (``workers/plot_data.py``)."""

    __tablename__ = "plot_data"

    #: names of the rows (the key scheme shared by workers/plot_data.py and the plot routes)
    SQUAT_PANELS = "squat-panels"
    SQUAT_CP_PREFIX = "squat-cp/"
    TIME_HISTORY_PREFIX = "time-history/"
    TRANSIT_CLEARANCE = "transit-clearance"

    job_id: Mapped[str] = mapped_column(ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    name: Mapped[str] = mapped_column(String(64), primary_key=True)
    payload: Mapped[dict[str, Any]] = mapped_column(JSON)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)


class IdempotencyRecord(Base):
    """A replayable answer to a POST with an ``Idempotency-Key``: the hash of method, path and
    body, the status, body and replayed headers; unique per organisation and key."""

    __tablename__ = "idempotency_records"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    org_id: Mapped[str] = mapped_column(ForeignKey("organisations.id", ondelete="CASCADE"))
    key: Mapped[str] = mapped_column(String(255))
    request_hash: Mapped[str] = mapped_column(String(64))
    status_code: Mapped[int] = mapped_column(Integer)
    response: Mapped[dict[str, Any]] = mapped_column(JSON)
    headers: Mapped[dict[str, Any]] = mapped_column(JSON)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)

    __table_args__ = (UniqueConstraint("org_id", "key"),)
