"""Command line: every command is one library call; one module per group of commands.

Help is formatted as plain text (``rich_markup_mode=None``), for every command and group:
rich markup would read the units in brackets, ``[m]``, ``[mm]``, ``[rad]``, as style tags and
drop them, and the rich formatter shows a type after flags that take no value (``--json <bool>``).
Help uses up to 120 columns of a wide terminal, so command summaries are not cut at 80.
"""

import typer

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  rich_markup_mode=None, context_settings={"max_content_width": 120},
                  help="locodyn: electromechanical dynamics of electric rail vehicles.")

from . import simulation, files, drivetrain, contact, durability, batch, reference  # noqa: E402,F401,I001  (registers the commands, in this order)

__all__ = ["app"]
