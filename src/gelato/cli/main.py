"""Entry point of the ``gelato`` console script.

Exit statuses (``shared/contracts.md``): 0 done and every constraint satisfied; 3 ran but some
constraint was not satisfied or part of the instruction is unsupported; 2 bad input or usage.
Errors are one sentence on stderr; ``--debug`` adds the traceback.
"""

from __future__ import annotations

import importlib
import importlib.util
import logging
import sys
import traceback
from typing import Any

import click

from gelato._version import __version__
from gelato.errors import GelatoError

__all__ = ["EXIT_BAD_INPUT", "EXIT_OK", "EXIT_UNSATISFIED", "cli", "main"]

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_UNSATISFIED = 3

#: command name -> "module:attribute" of its click command: the one table of that dispatch. Modules
#: are imported only when their command runs, so `gelato --help` stays fast.
COMMANDS: dict[str, str] = {
    "demo": "gelato.cli.demo:demo",
    "parse": "gelato.cli.parse:parse",
    "reshape": "gelato.cli.reshape:reshape",
    "robot": "gelato.cli.robot:robot",
    "simulate": "gelato.cli.simulate:simulate",
    "session": "gelato.cli.session:session",
    "view": "gelato.cli.view:view",
    "serve": "gelato.cli.serve:serve",
    "schema": "gelato.cli.schema:schema",
    "dataset": "gelato.cli.dataset:dataset",
    "eval": "gelato.cli.evaluate:evaluate",
    "register": "gelato.cli.perception:register",
    "render": "gelato.cli.perception:render",
}

_HELP = {
    "demo": "Run the built-in dinner-table example offline; write its figure and report.",
    "parse": "Turn an instruction into constraints (JSON) without reshaping anything.",
    "reshape": "Reshape a sample's trajectory from its instruction; write the result JSON.",
    "robot": "Turn a path into a Panda joint trajectory inside its limits (JOINTS.json, a ROS 2 bag).",
    "simulate": "Run a joint trajectory on a simulated Panda among the objects (MuJoCo; SIM.json, an MP4).",
    "session": "Correct a sample's path turn by turn (undo, redo, more, less) from the terminal or a pipe.",
    "view": "The same session in a browser: a 3-D viewer on 127.0.0.1 with an Instruction box.",
    "serve": "An HTTP JSON service on 127.0.0.1: /health, /schema, /parse, /reshape, /docs.",
    "schema": "Print the JSON Schema of the constraint records.",
    "dataset": "Generate synthetic datasets (ds1, ds2, ds3, latte).",
    "eval": "Evaluate gelato and baselines on a dataset folder; write a report.",
    "register": "Turn a folder of multi-view RGB-D images into a scene of primitives.",
    "render": "Render a scene into a folder of synthetic multi-view RGB-D images.",
}


def _available(name: str) -> bool:
    module = COMMANDS[name].split(":")[0]
    return importlib.util.find_spec(module) is not None


class _LazyGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return [name for name in COMMANDS if _available(name)]

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in COMMANDS or not _available(cmd_name):
            return None
        module_name, attr = COMMANDS[cmd_name].split(":")
        command: click.Command = getattr(importlib.import_module(module_name), attr)
        return command

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, _HELP.get(name, "")) for name in self.list_commands(ctx)]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="gelato")
@click.option("--debug", is_flag=True, help="Show tracebacks and debug logging.")
@click.option("-v", "--verbose", is_flag=True, help="Log progress to stderr.")
@click.pass_context
def cli(ctx: click.Context, debug: bool, verbose: bool) -> None:
    """gelato: reshape robot trajectories from plain-language instructions.

    Exit status: 0 done and every constraint satisfied; 3 some constraint not satisfied or part of the
    instruction unsupported; 2 bad input or usage.
    """
    ctx.ensure_object(dict)
    ctx.obj["debug"] = debug
    level = logging.DEBUG if debug else (logging.INFO if verbose else logging.WARNING)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)


def _sentence(exc: BaseException | str) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if text.endswith((".", "?", "!")) else text + "."


def main(argv: list[str] | None = None) -> Any:
    """Run the CLI; map errors to one sentence on stderr and the documented exit status."""
    args = sys.argv[1:] if argv is None else argv
    debug = "--debug" in args
    try:
        rv = cli.main(args=args, prog_name="gelato", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return _exit(exc.exit_code)
    except click.exceptions.Abort:
        click.echo("gelato: aborted.", err=True)
        return _exit(EXIT_BAD_INPUT)
    except click.ClickException as exc:  # usage errors: unknown option, missing argument, bad value
        click.echo(f"gelato: {_sentence(exc.format_message())}", err=True)
        if isinstance(exc, click.UsageError) and exc.ctx is not None:
            click.echo(f"Try '{exc.ctx.command_path} --help'.", err=True)
        return _exit(EXIT_BAD_INPUT)
    except GelatoError as exc:
        if debug:
            traceback.print_exc()
        click.echo(f"gelato: {_sentence(exc)}", err=True)
        return _exit(EXIT_BAD_INPUT)
    except KeyboardInterrupt:
        click.echo("gelato: interrupted.", err=True)
        return _exit(130)
    except Exception as exc:  # a bug of ours: still one sentence, traceback on --debug
        if debug:
            traceback.print_exc()
        click.echo(
            f"gelato: internal error ({type(exc).__name__}: {_sentence(exc)}) Rerun with --debug "
            "for the traceback.",
            err=True,
        )
        return _exit(EXIT_INTERNAL)
    return _exit(rv if isinstance(rv, int) else EXIT_OK)


def _exit(code: int | None) -> Any:
    sys.exit(code or 0)


if __name__ == "__main__":  # pragma: no cover
    main()
