"""What every figure route answers: the figure's bytes (a PlotUnavailable becomes a 409
``/problems/plot-unavailable``) with its media type and a short private cache."""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fastapi.responses import Response

from ..plots import MEDIA_TYPES, draw, render
from ..plots.figure import PlotUnavailable
from ..problems import Problem

IMAGE_HEADERS = {"Cache-Control": "private, max-age=300"}


def plot_bytes(make: Callable[[], Any], fmt: str) -> bytes:
    """``render(draw(make()), fmt)``; a PlotUnavailable from ``make`` is a 409 ``plot-unavailable``."""
    try:
        data = make()
    except PlotUnavailable as exc:
        raise Problem(409, str(exc), slug="plot-unavailable", title="Figure not available for this result") from None
    return render(draw(data), fmt)


def image(body: bytes, fmt: str) -> Response:
    return Response(body, media_type=MEDIA_TYPES[fmt], headers=IMAGE_HEADERS)
