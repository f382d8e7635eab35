"""The ``cuspidal`` command: one sub-command per module of this package (classify, atlas, oracle, posture,
catalogue, track)."""

from __future__ import annotations

import argparse
import textwrap
import logging
import os
import sys
from concurrent.futures.process import BrokenProcessPool
from importlib.metadata import PackageNotFoundError, version as installed

from kinematics import CuspidalError

from . import (atlas as cmd_atlas, catalogue as cmd_catalogue, classify as cmd_classify, oracle as cmd_oracle,
               posture as cmd_posture, track as cmd_track)
from ..arguments import OneLineParser, fail
from .batch import one_line

PROG = "cuspidal"

#: The units of the inputs, at the end of every command's --help (one angle unit per input kind).
UNITS = ("units: angles are in radians in chain documents (--chain: alpha, theta_offset) and in CSV files "
         "(--chains-csv: alpha2, alpha3), |angle| <= 2 pi; a CSV column named alpha2_deg or alpha3_deg takes "
         "degrees instead. Lengths are in any one unit (a chain's below 2**1023 in magnitude). "
         "(cuspidal atlas --chains takes degrees on its command line.)")

#: Sub-command modules; each has add_parser(subparsers) that sets ``run``.
COMMANDS = [cmd_classify, cmd_atlas, cmd_oracle, cmd_posture, cmd_catalogue, cmd_track]

#: The distribution whose metadata gives ``--version``.
DISTRIBUTION = "cuspidal3r"

DESCRIPTION = ("Cuspidal 3R manipulators toolkit. Two kinds of input:\n"
               "  a design of the orthogonal family of Baili, Wenger and Chablat (2004): --d2 --d3 --d4 --r2,\n"
               "    or a CSV of designs (--csv FILE);\n"
               "  any 3R positioning chain: a chain document (--chain FILE: modified DH, DH or POE),\n"
               "    or a CSV of chains (--chains-csv FILE); `cuspidal catalogue` lists example chains\n"
               "    and writes their documents.")

EPILOG = """\
examples:
  cuspidal classify --d3 2 --d4 1.5 --r2 1          # a design of the paper's family
  cuspidal catalogue seed-fig2a > chain.json        # a chain document ...
  cuspidal classify --chain chain.json              # ... of any 3R chain
  cuspidal <command> --help                         # each command's inputs and examples"""


def version() -> str:
    """The installed version of the toolkit (package metadata), or a note that it is not installed."""
    try:
        return installed(DISTRIBUTION)
    except PackageNotFoundError:
        return "unknown (not installed: run from a source tree; pip install . gives the version)"


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=DESCRIPTION, epilog=EPILOG,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    parser.add_argument("--version", action="version", version=f"{PROG} {version()}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    for module in COMMANDS:
        module.add_parser(sub)
    for name, command in sub.choices.items():
        if name not in ("atlas", "catalogue"):  # atlas states its own units (degrees on its command line)
            command.epilog = (command.epilog + "\n\n" if command.epilog else "") + textwrap.fill(UNITS, 100)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one command; the exit status (0 done, 1 some rows or the search failed, 2 bad input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse's --help (0) or its one-line usage error (2)
        return exc.code if isinstance(exc.code, int) else 2
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(name)s: %(message)s")
    if sys.stdout is None:  # started with stdout closed (`>&-`): every command writes its results there
        return fail(PROG, "standard output is closed: the results cannot be written (redirect it to a file "
                          "or /dev/null instead of closing it)")
    try:
        return int(args.run(args))
    except BrokenPipeError:
        # the reader went away (e.g. `| head`): stop quietly, as Unix tools do
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (AttributeError, OSError, ValueError):  # no file descriptor (an in-process caller's stream)
            pass
        return 141
    except (CuspidalError, ValueError, ArithmeticError, OSError) as exc:
        return fail(PROG, one_line(exc))
    except BrokenProcessPool:
        return fail(PROG, "a worker process died (killed or out of memory); rows after the last one written were "
                          "not processed")
    except KeyboardInterrupt:
        return fail(PROG, "interrupted", 130)
    except RecursionError:
        return fail(PROG, "the input is nested too deeply")
    except Exception as exc:  # noqa: BLE001 - a bug: one line (the traceback with -v), never a traceback
        logging.getLogger(PROG).info("internal error", exc_info=True)
        return fail(PROG, f"internal error ({type(exc).__name__}): {exc}" + ("" if args.verbose else
                                                                              " (run with -v for the traceback)"), 1)

