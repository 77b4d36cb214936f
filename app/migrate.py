"""Run the Alembic migrations programmatically (no ``alembic.ini`` needed).

``fairway serve`` and ``fairway db upgrade`` call :func:`upgrade`.
"""
from __future__ import annotations

from pathlib import Path

from alembic import command
from alembic.config import Config
from alembic.script import ScriptDirectory

import migrations

from .core.settings import load_settings


def alembic_config(database_url: str | None = None):
    """An Alembic ``Config`` pointing at the packaged ``migrations`` folder."""
    url = database_url or load_settings().database_url_resolved
    cfg = Config()
    # __path__, not __file__: an editable install made before migrations/ had an
    # __init__.py maps it as a namespace package (no __file__).
    cfg.set_main_option("script_location", str(Path(next(iter(migrations.__path__))).resolve()))
    # ConfigParser interpolation: a literal '%' in a password must be doubled.
    cfg.set_main_option("sqlalchemy.url", url.replace("%", "%%"))
    return cfg


def upgrade(database_url: str | None = None, revision: str = "head") -> None:
    """Bring the database at ``database_url`` (default: the settings') to ``revision``."""
    command.upgrade(alembic_config(database_url), revision)


def current_heads() -> tuple[str, ...]:
    """The head revision(s) of the packaged migrations."""
    return tuple(ScriptDirectory.from_config(alembic_config("sqlite://")).get_heads())
