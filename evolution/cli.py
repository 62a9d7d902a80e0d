"""What every command shares: user errors as one line and exit status 2, and Ctrl-C."""

from __future__ import annotations

import sys
from typing import Callable, NoReturn, Sequence

from shepherd_pymunk.program import ProgramError
from shepherd_pymunk.scenario import ScenarioError

EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


class UserError(Exception):
    """A mistake in what the user asked for; its message is one line that says what and where."""


def run_command(main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None) -> NoReturn:
    """Run a command's `main(argv)` and exit with its status.

    A ScenarioError, ProgramError or UserError prints `error: <message>` on stderr and
    exits 2 with no traceback; Ctrl-C exits 130.
    """
    try:
        status = main(argv)
    except (ScenarioError, ProgramError, UserError) as error:
        print(f"error: {error}", file=sys.stderr)
        sys.exit(EXIT_USAGE)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(EXIT_INTERRUPTED)
    sys.exit(status)
