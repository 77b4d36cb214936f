"""``fairway keys``: create, revoke and list API keys (database from the settings).

``fairway keys create --org NAME`` prints a description line and then the new
key alone on the last line (``KEY=$(fairway keys create --org x | tail -n 1)``);
the key is shown only this once.
"""
from __future__ import annotations

import argparse

from . import CLIError


def register(subparsers) -> None:
    p = subparsers.add_parser("keys", help="manage API keys")
    sub = p.add_subparsers(dest="keys_command", metavar="ACTION")
    p.set_defaults(func=lambda args: p.print_help() or 2)

    c = sub.add_parser("create", help="create a key for an organisation (created if new); prints the key once")
    c.add_argument("--org", required=True, help="organisation name")
    c.set_defaults(func=_create)

    r = sub.add_parser("revoke", help="revoke a key by id or prefix")
    r.add_argument("key", metavar="KEY_ID|PREFIX")
    r.set_defaults(func=_revoke)

    lst = sub.add_parser("list", help="list keys (prefix, organisation, created, revoked)")
    lst.add_argument("--org", help="only this organisation")
    lst.set_defaults(func=_list)


def _session():
    from ..core.db import session_scope  # noqa: PLC0415 heavy (pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module
    from ..core.settings import load_settings  # noqa: PLC0415 heavy (pydantic): kept out of `fairway --help`, which imports every command module
    from ..migrate import upgrade  # noqa: PLC0415 heavy (pydantic): kept out of `fairway --help`, which imports every command module

    settings = load_settings()
    upgrade(settings.database_url_resolved)
    return session_scope(settings)


def _create(args: argparse.Namespace) -> int:
    from ..auth import create_key  # noqa: PLC0415 heavy (fastapi, pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module

    if not args.org.strip():
        raise CLIError("--org: must not be empty")
    with _session() as session:
        row, key = create_key(session, args.org)
        print(f"created key {row.id} (prefix {row.prefix}) for organisation {args.org.strip()!r}; "
              "store it now, it is not shown again:")
        print(key)
    return 0


def _revoke(args: argparse.Namespace) -> int:
    from ..auth import revoke_key  # noqa: PLC0415 heavy (fastapi, pydantic, sqlalchemy): kept out of `fairway --help`, which imports every command module

    with _session() as session:
        row = revoke_key(session, args.key)
        if row is None:
            raise CLIError(f"no key with id or prefix {args.key!r}")
        assert row.revoked_at is not None  # revoke_key returns the key revoked (now or before)
        print(f"revoked key {row.id} (prefix {row.prefix}) at {row.revoked_at.isoformat()}")
    return 0


def _list(args: argparse.Namespace) -> int:
    from sqlalchemy import select  # noqa: PLC0415 heavy (sqlalchemy): kept out of `fairway --help`, which imports every command module

    from ..core.models import ApiKey, Organisation  # noqa: PLC0415 heavy (sqlalchemy): kept out of `fairway --help`, which imports every command module

    with _session() as session:
        q = select(ApiKey, Organisation.name).join(Organisation).order_by(ApiKey.created_at)
        if args.org:
            q = q.where(Organisation.name == args.org)
        rows = session.execute(q).all()
        print(f"{'id':32}  {'prefix':12}  {'organisation':20}  {'created':25}  revoked")
        for key, org in rows:
            revoked = key.revoked_at.isoformat(timespec="seconds") if key.revoked_at else "-"
            created = key.created_at.isoformat(timespec="seconds")
            print(f"{key.id:32}  {key.prefix:12}  {org[:20]:20}  {created:25}  {revoked}")
    return 0
