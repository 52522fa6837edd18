"""Formatted tables as fixed-width text and as HTML (shared by the mode and r.m.s. tables)."""

from __future__ import annotations

import html
from collections.abc import Collection, Sequence

__all__ = ["html_table", "text_table"]


def text_table(headers: Sequence[str], rows: Sequence[Sequence[str]], *,
               left: Collection[int] = ()) -> str:
    """Fixed-width text: columns in ``left`` left-aligned, the others right-aligned.

    Parameters
    ----------
    headers : sequence of str
        Column headers.
    rows : sequence of sequence of str
        Already formatted cells, one row per line.
    left : collection of int, optional
        Indices of the left-aligned columns.

    Returns
    -------
    str
    """
    widths = [max(len(text) for text in column) for column in zip(headers, *rows, strict=True)]

    def line(values: Sequence[str]) -> str:
        parts = [value.ljust(width) if i in left else value.rjust(width)
                 for i, (value, width) in enumerate(zip(values, widths, strict=True))]
        return "  ".join(parts).rstrip()

    return "\n".join([line(headers), *(line(row) for row in rows)])


def html_table(headers: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """An HTML ``<table>`` with escaped cells (for an ipywidgets HTML).

    Parameters
    ----------
    headers : sequence of str
        Column headers.
    rows : sequence of sequence of str
        Already formatted cells.

    Returns
    -------
    str
    """
    head = "".join(f"<th>{html.escape(text)}</th>" for text in headers)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(text)}</td>" for text in row) + "</tr>"
                   for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"
