"""Markdown pieces of the model reference: tables, text blocks, anchors, values as TOML writes them."""

from __future__ import annotations

import inspect
import math
import re

import numpy as np

ROLE = re.compile(r":(?:mod|func|class|meth|data|attr):`~?([^`]+)`")


def anchor(name: str) -> str:
    """An anchor id for a dotted name (stable: it does not depend on the headings' wording)."""
    return re.sub(r"[^a-z0-9_-]+", "-", name.lower()).strip("-")


def link(text: str, name: str) -> str:
    return f"[{text}](#{anchor(name)})"


def heading(level: int, text: str, name: str | None = None) -> str:
    """A heading, preceded by an explicit anchor when a name is given."""
    target = f'<a id="{anchor(name)}"></a>\n\n' if name else ""
    return f"{target}{'#' * level} {text}\n"


def cell(text) -> str:
    """Text fit for one table cell: one line, pipes escaped."""
    return " ".join(str(text).split()).replace("|", "\\|")


def table(header: list[str], rows: list[list]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(cell(value) for value in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def text_block(text: str | None) -> str:
    """A docstring as it is written (its equations keep their lines and alignment)."""
    text = inspect.cleandoc(text or "").strip()
    if not text:
        return "*(no description)*\n"
    return f"```text\n{text}\n```\n"


def code(text) -> str:
    return f"`{text}`"


def value_text(value) -> str:
    """A value as it would be written in TOML: strings quoted, booleans lower case."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "unset"
    if isinstance(value, float):
        if not math.isfinite(value):
            return "inf" if value > 0 else "-inf" if value < 0 else "nan"
        text = repr(value)
        if abs(value) >= 1e6 and "e" not in text:  # 2.1e11, not 210000000000.0
            text = np.format_float_scientific(value, unique=True, trim="-")
        if "e" in text:  # one spelling of the exponent: 5.2e-6, 1e16
            mantissa, exponent = text.split("e")
            text = f"{mantissa}e{int(exponent)}"
        return text
    if isinstance(value, str):
        return '"' + value.replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(value_text(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {value_text(v)}" for k, v in value.items()) + "}"
    return str(value)


def first_line(text: str | None) -> str:
    """The summary of a docstring: its first paragraph, on one line."""
    paragraph = inspect.cleandoc(text or "").strip().split("\n\n")[0]
    return " ".join(paragraph.split())
