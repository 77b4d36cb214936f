"""Service settings: one object, read from ``FAIRWAY_*`` environment variables.

Every setting is an environment variable with the ``FAIRWAY_`` prefix
(``FAIRWAY_HOME``, ``FAIRWAY_DATABASE_URL``, ...). The API receives the object
by dependency injection (``create_app(settings)`` stores it on the app; routes
ask for it with ``Depends(get_settings)``), the workers and the CLI build it
with :func:`load_settings`. See ``docs/service.md`` for the table.

Sizes are in bytes (``*_bytes``), durations in seconds (``*_s``).
"""
from __future__ import annotations

from pathlib import Path

from limits import parse_many
from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

KIB = 1024
MIB = 1024 * KIB


class Settings(BaseSettings):
    """The service's configuration. Paths are expanded (``~``) and made absolute."""

    model_config = SettingsConfigDict(env_prefix="FAIRWAY_", extra="ignore")

    home: Path = Field(
        default=Path("~/.fairway"),
        description="Folder for the default SQLite database, uploaded meshes and the embedded broker.",
    )
    database_url: str | None = Field(
        default=None, description="SQLAlchemy URL; default sqlite:///<HOME>/fairway.db."
    )
    broker_url: str | None = Field(
        default=None,
        description="Celery broker URL (e.g. redis://host:6379/0); default the embedded server-less "
        "broker chosen in app/core/broker.py (kombu SQLAlchemy transport on <HOME>/broker.db).",
    )
    result_backend: str | None = Field(
        default=None,
        description="Celery result backend (job results themselves are rows in the database); default chosen "
        "in app/core/broker.py: Redis when the broker is Redis, else Celery's database backend.",
    )

    # Bounds on what one request may ask for (documented in docs/service.md).
    max_body_bytes: int = Field(default=1 * MIB, gt=0, description="Largest JSON request body.")
    max_upload_bytes: int = Field(default=50 * MIB, gt=0, description="Largest multipart request (mesh upload).")
    max_batch_size: int = Field(default=100, gt=0, description="Most requests in one batch.")
    max_offsets: int = Field(default=64, gt=0, description="Most track offsets in one squat study.")
    max_page_size: int = Field(default=100, gt=0, description="Largest page of a list.")
    default_page_size: int = Field(default=20, gt=0, description="Page size when none is asked for.")

    # Jobs.
    job_max_attempts: int = Field(default=3, gt=0, description="Attempts before a job is failed for good.")
    job_base_time_s: int = Field(default=120, gt=0, description="Time limit of a job: base part, s.")
    job_time_per_unit_s: int = Field(
        default=60, gt=0, description="Time limit of a job: seconds per offset and mesh-size unit."
    )
    heartbeat_timeout_s: int = Field(
        default=120, gt=0, description="A running job whose heartbeat is older than this is re-queued by the reaper."
    )

    queue: str = Field(default="fairway", min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.-]+$",
                       description="Broker queue of the jobs (the API sends to it, workers consume it).")

    api_processes: int = Field(
        default=1, ge=1, le=64,
        description="API processes ``fairway serve`` runs on one port (uvicorn workers; --api-processes wins).",
    )

    # Rate limits (app/ratelimit.py): the ``limits`` notation, "N/second|minute|hour|day", ";"-separated.
    rate_limit_enabled: bool = Field(default=True, description="Answer 429 beyond the rate limits below.")
    rate_limit_per_client: str = Field(
        default="1200/minute", description="Requests of one client address (all paths but /healthz).")
    rate_limit_per_key: str = Field(default="600/minute", description="Requests carrying one API key.")
    rate_limit_auth_failures: str = Field(
        default="10/minute;100/hour",
        description="401 answers to one client address; beyond them every request of that client is a 429.")
    rate_limit_storage_url: str | None = Field(
        default=None, description="Where the counters live: unset, this process's memory; redis://host:port/db "
        "to share them between API processes and machines.")

    cors_origins: str = Field(
        default="", description="Comma-separated origins allowed by CORS; empty (default) turns CORS off."
    )

    @field_validator("rate_limit_per_client", "rate_limit_per_key", "rate_limit_auth_failures")
    @classmethod
    def _rate_limit(cls, value: str) -> str:
        try:
            parse_many(value)
        except ValueError:
            raise ValueError(f"must be like '600/minute' or '10/minute;100/hour', got {value!r}") from None
        return value

    @field_validator("home", mode="after")
    @classmethod
    def _absolute_home(cls, value: Path) -> Path:
        return value.expanduser().resolve()

    # Derived values -------------------------------------------------------
    @property
    def database_url_resolved(self) -> str:
        """The database URL, defaulting to SQLite in HOME."""
        return self.database_url or f"sqlite:///{self.home / 'fairway.db'}"

    @property
    def meshes_dir(self) -> Path:
        """Where uploaded meshes are stored, named by their sha256."""
        return self.home / "meshes"

    @property
    def cors_origin_list(self) -> list[str]:
        return [o.strip() for o in self.cors_origins.split(",") if o.strip()]


def load_settings(**overrides) -> Settings:
    """Read the settings from the environment (overrides win)."""
    return Settings(**overrides)
