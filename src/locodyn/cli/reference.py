"""Command writing the model reference generated from the code's declarations."""

from __future__ import annotations

from pathlib import Path

import typer

from . import app
from .common import check_target, fail


@app.command()
def reference(
    out: Path = typer.Option(Path("model-reference.md"), "--out", "-o", help="Markdown file to write"),
    check: bool = typer.Option(False, "--check",
                               help="write nothing; exit 1 if FILE differs from what the code declares"),
):
    """The model reference: component kinds, physics equations, schemas, sources and result variables."""
    from ..reference import COMMAND, generate

    if out.is_dir():
        fail(f"--out {out}: is a folder; give the reference file")
    if not check:
        check_target(out)
    text = generate()
    if check:
        current = out.read_text(encoding="utf-8") if out.is_file() else None
        if current != text:
            state = "does not exist" if current is None else "differs from what the code declares"
            typer.echo(f"{out} {state}; regenerate it with '{COMMAND}'", err=True)
            raise typer.Exit(1)
        typer.echo(f"{out} is up to date")
        return
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    typer.echo(f"reference: {out}")
