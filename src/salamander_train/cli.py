"""How sub-commands report failures: one `error: ...` line on stderr and exit code 2.

A wrong path or a foreign file is the user's mistake, not a bug, so it gets a message that names
the file instead of a traceback.
"""

import contextlib
import sys
from collections.abc import Iterator
from typing import NoReturn

from salamander.config import ConfigError
from salamander.policy_io import PolicyFileError

EXIT_USAGE = 2


def fail(message: str) -> NoReturn:
    """Print `error: message` on stderr and exit with EXIT_USAGE."""
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(EXIT_USAGE)


@contextlib.contextmanager
def cli_errors() -> Iterator[None]:
    """Turn policy-file and configuration errors raised inside the block into `fail`."""
    try:
        yield
    except (PolicyFileError, ConfigError) as err:
        fail(str(err))
