"""The ``scoria`` command line: one sub-command per module in ``scoria.commands``.

Each ``scoria/commands/<name>.py`` defines ``register(subparsers)``, which adds its
parser and sets ``func`` (called with the parsed arguments; returns an exit code).
Bad input becomes one line on stderr and exit status 2, never a traceback: a
:class:`scoria.errors.ScoriaInputError` raised by a command, a bad option value (the parser's
own message, on one line), or an operating-system error on a file the user named (permission
denied, disk full). Ctrl-C is exit 130 with one line. Exit status 3 is not used by scoria
(it means "not settled" for the simulations, docs/contracts.md).
"""
import argparse
import importlib
import sys

from .errors import ScoriaInputError

# Order = order in ``scoria --help``.
COMMANDS = [
    "analyze", "report", "psd", "repose", "calibrate",
    "measurements", "compare", "diagnose", "history",
]


class OneLineParser(argparse.ArgumentParser):
    """argparse parser whose errors are one line (no usage block), exit status 2.

    ``add_subparsers`` builds the sub-command parsers with the parser's own class, so every
    ``scoria COMMAND`` parser behaves the same.
    """

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {' '.join(str(message).split())} "
                     f"(see '{self.prog} --help')\n")


EPILOG = """\
exit status: 0 done; 2 bad input or a refused output folder/file (one line on stderr, nothing
written); 130 interrupted (Ctrl-C; the previous output is unchanged).
output folders: a command writes its own folder (marker .scoria-output.json) and replaces an
existing one only when it is that command's earlier output; it never deletes, replaces or
hides a file it did not write, and never writes into the folder it reads (docs/contracts.md).
"""


def build_parser():
    parser = OneLineParser(
        prog="scoria",
        description="Fabric analysis of DEM sphere packings of volcanic scoria "
                    "(reads the runs/<name>/ export folders written by yade_scripts/).",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from . import __version__
    parser.add_argument("--version", action="version", version=f"scoria {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        module = importlib.import_module(f"scoria.commands.{name}")
        module.register(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:           # --help (0) or a bad option (2, one line already printed)
        return exc.code if isinstance(exc.code, int) else 2
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except ScoriaInputError as exc:
        print(f"scoria {args.command}: error: {str(exc).replace(chr(10), ' ')}", file=sys.stderr)
        return 2
    except OSError as exc:
        # a file the user named cannot be read or written (permissions, disk full, ...)
        name = f"{exc.filename}: " if exc.filename else ""
        print(f"scoria {args.command}: error: {name}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"scoria {args.command}: interrupted; no partial output was written", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
