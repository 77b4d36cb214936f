"""Errors the core raises; ``app.problems`` answers them as RFC 9457 problem+json.

Bad input is ``solvers.errors.InputError(field, rule)`` (422 naming the dotted
field). The others carry the occurrence's ``detail`` and, when the kind of
problem has its own name, ``code`` (the problem type's slug, e.g.
``job-finished``) and ``title``; without them the answer takes its status's
default type and title.
"""
from __future__ import annotations


class DomainError(Exception):
    """A request the core refuses or cannot serve: ``detail`` says why, for the caller."""

    def __init__(self, detail: str, *, code: str | None = None, title: str | None = None):
        self.detail = detail
        self.code = code
        self.title = title
        super().__init__(detail)


class NotFound(DomainError):
    """No such resource for the caller's organisation (404)."""


class Conflict(DomainError):
    """The resource's state does not allow it: a job not finished yet, or already finished (409)."""


class Unavailable(DomainError):
    """Something the request needs is not on this server now, e.g. a catalogue vessel's hull data (503)."""
