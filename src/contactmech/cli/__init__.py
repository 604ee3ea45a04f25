"""The ``contactmech`` command: one subcommand per capability, plus ``demo``.

Each subcommand lives in its own module of this package and exposes
``register(subparsers) -> None``, which adds its parser and sets ``run=...`` as a default;
``run(args) -> int`` returns the exit status. Errors a user caused become one line on stderr
and exit status 2:

- a bad command line (argparse's usage error, printed on one line; argparse exits);
- a :class:`~contactmech.errors.ContactMechError` (bad file, bad value, unwritable output);
- an :class:`OSError` left over from writing an output (no permission, full disk), named by
  its path;
- as a last line of defence, arithmetic that overflows or turns invalid on the given values:
  every ``RuntimeWarning`` (numpy's overflow / invalid-value warnings) is raised as an error
  while a command runs, so that no warning and no NaN result reaches a user, and it and any
  :class:`ArithmeticError` (Python's float overflow, division by zero) are reported as a
  "numerical failure". That message means a check naming the offending field is missing
  upstream: ``tests/cli/test_fuzz.py`` with ``CONTACTMECH_FUZZ_STRICT=1`` finds such cases.

Anything else is a bug: one line, exit status 1, and ``CONTACTMECH_DEBUG=1`` shows the
traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from collections.abc import Sequence
from typing import NoReturn

from contactmech.cli._common import flush_warnings
from contactmech.errors import ContactMechError
from contactmech.schema import naming_file

__all__ = ["build_parser", "main"]

#: Subcommands, in the order ``contactmech --help`` lists them; each is the module of this
#: package of the same name with ``-`` written ``_``.
SUBCOMMANDS = (
    "demo",
    "grasp",
    "plan-grasp",
    "push",
    "simulate",
    "lcp",
    "plan",
    "dmp",
    "grasp-dataset",
    "learn-grasp",
    "plan-push",
    "plan-task",
    "push-mpc",
    "identify",
    "perceive",
    "track",
)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line too (subcommand parsers inherit it)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {_one_line(message)} (see {self.prog} --help)\n")


def build_parser(subcommands: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser with every subcommand of :data:`SUBCOMMANDS` registered, or only
    those of ``subcommands``."""
    from contactmech import __version__

    parser = _Parser(
        prog="contactmech",
        description="Mechanics of robotic manipulation: grasps, pushing, contact dynamics.",
    )
    parser.add_argument("--version", action="version", version=f"contactmech {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in SUBCOMMANDS if subcommands is None else subcommands:
        module = importlib.import_module(f"contactmech.cli.{name.replace('-', '_')}")
        module.register(sub)
    return parser


def _one_line(text: str) -> str:
    """Error messages are one line: embedded newlines (e.g. from names) are escaped."""
    return text.replace("\r", "\\r").replace("\n", "\\n")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``contactmech`` script; returns the exit status.

    A command line that starts with its subcommand gets a parser with only that one
    registered: the same parse and messages, without importing and registering the other
    subcommands (about 15 ms, paid by every run). Anything else (``--help``, ``--version``,
    an unknown command) gets the whole parser.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    first = argv[:1] if argv and argv[0] in SUBCOMMANDS else None
    args = build_parser(first).parse_args(argv)

    def fail(message: str, status: int = 2) -> int:
        flush_warnings(print_them=False)  # one line: the error
        print(f"contactmech {args.command}: {message}", file=sys.stderr)
        return status

    flush_warnings(print_them=False)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            with naming_file(_input_file(args)):
                status = args.run(args)
        flush_warnings()  # the command's warnings, now that it succeeded
    except ContactMechError as exc:
        return fail(f"error: {_one_line(str(exc))}")
    except KeyboardInterrupt:
        return fail("interrupted", 130)
    except BrokenPipeError:  # e.g. `contactmech push FILE --json | head`: the reader is gone
        # point stdout at /dev/null so that the interpreter's final flush stays quiet
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141  # what a shell reports for a process ended by SIGPIPE
    except OSError as exc:  # reading is checked by the file readers: this is an output
        if os.environ.get("CONTACTMECH_DEBUG"):
            raise
        return fail(f"error: {_one_line(_os_error(exc))}")
    except (RuntimeWarning, ArithmeticError) as exc:  # overflow, float division by zero
        if os.environ.get("CONTACTMECH_DEBUG"):
            raise
        detail = exc.args[-1] if isinstance(exc, OverflowError) and exc.args else exc
        return fail(
            f"error: {NUMERICAL_FAILURE} ({_one_line(str(detail))}); "
            "the input's values are probably too large or too small"
        )
    except Exception as exc:  # the last line of defence: never show a user a traceback
        if os.environ.get("CONTACTMECH_DEBUG"):
            raise
        return fail(
            f"internal error ({type(exc).__name__}: {_one_line(str(exc))}); "
            "set CONTACTMECH_DEBUG=1 for a traceback and please report it",
            1,
        )
    return int(status or 0)


def _input_file(args: argparse.Namespace) -> str:
    """The file a command reads (its positional ``file``, ``scene``, ``object`` or
    ``dataset``), named by :func:`~contactmech.schema.naming_file` in errors; ``""`` if none."""
    for dest in ("file", "scene", "object", "dataset"):
        value = getattr(args, dest, None)
        if isinstance(value, str) and value:
            return value
    return ""


#: Start of the message of an arithmetic failure caught by :func:`main`.
NUMERICAL_FAILURE = "numerical failure"


def _os_error(exc: OSError) -> str:
    """``cannot write PATH (reason)`` for an OS error while writing an output."""
    reason = exc.strerror or str(exc)
    if exc.filename is None:
        return f"cannot write output ({reason})"
    return f"cannot write {exc.filename} ({reason})"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
