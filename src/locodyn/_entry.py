"""The `locodyn` command's entry point: the command line, with an interrupt answered at any time.

Nothing heavy is imported before the handler is in place, so Ctrl-C while the libraries load, the
run is assembled or compiled ends with a message, not a traceback. During a run the integrator
itself keeps the results so far (marked incomplete); see `locodyn run`. SIGTERM is answered the
same way.
"""

import signal
import sys


def _terminated(signum, frame):
    # a batch system ending a job (SIGTERM) is answered like Ctrl-C: the results so far are kept,
    # marked incomplete, instead of a half-written temporary file
    raise KeyboardInterrupt


def main() -> None:
    signal.signal(signal.SIGTERM, _terminated)
    try:
        from .cli import app

        app()
    except KeyboardInterrupt:
        print("error: interrupted; nothing was written", file=sys.stderr)
        sys.exit(130)
