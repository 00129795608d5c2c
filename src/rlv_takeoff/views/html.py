"""The pieces every HTML report is made of: a value as a cell, a table, an embedded figure."""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Sequence
from pathlib import Path

from matplotlib.figure import Figure

from rlv_takeoff.studies.text import format_value


def cell(value: object) -> str:
    """A value as the text of an HTML cell (``format_value``, escaped)."""
    return html.escape(format_value(value))


def html_table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """Rows of values (text as it is, numbers and flags by ``format_value``) under
    ``header`` as an HTML table."""
    head = "".join(f"<th>{html.escape(label)}</th>" for label in header)
    body = "".join("<tr>" + "".join(f"<td>{cell(c)}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _img(data: bytes, alt: str) -> str:
    png = base64.b64encode(data).decode()
    return f"<img alt='{html.escape(alt)}' src='data:image/png;base64,{png}'>"


def png_file(path: Path, alt: str) -> str:
    """The PNG file ``path`` embedded in the page."""
    return _img(path.read_bytes(), alt)


def png_figure(fig: Figure, alt: str) -> str:
    """``fig`` drawn as a PNG embedded in the page."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    return _img(buffer.getvalue(), alt)
