"""``gelato parse FILE ["instruction"]``: an instruction -> constraints, printed as JSON.

Exit status: 0 when every part was understood, 3 when some part is unsupported (it is listed in
``unsupported``), 2 for bad input: an unknown or ambiguous object, an empty instruction, a file that
cannot be read (the main entry point prints the one-sentence error).
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path
from typing import Any

import click

from gelato._jsonio import read_json
from gelato.cli._common import language_options, llm_options
from gelato.errors import InputError
from gelato.scene import scene_from_dict

EXIT_OK = 0
EXIT_UNSUPPORTED = 3


def _instructions(data: Any, path: Path, given: str | None) -> list[str]:
    if given is not None:
        return [given]
    if isinstance(data, dict):
        if isinstance(data.get("instructions"), list):
            items = data["instructions"]
            if not all(isinstance(i, str) for i in items):
                raise InputError(f"{path}: 'instructions' must be a list of strings")
            return list(items)
        if isinstance(data.get("instruction"), str):
            return [data["instruction"]]
    raise InputError(
        f"{path} has no 'instruction' or 'instructions'; give the instruction after the file name, "
        f'e.g. gelato parse {path.name} "slow down near the vase"'
    )


def _explain(result: dict[str, Any]) -> None:
    from gelato.constraints import parse_constraints

    for record, raw in zip(parse_constraints(result["constraints"]), result["constraints"], strict=True):
        source = f'   <- "{raw["text"]}"' if raw.get("text") else ""
        click.echo(f"{raw.get('order', '-')}. {record.describe()}{source}", err=True)
    for item in result["unsupported"]:
        click.echo(f'unsupported: "{item["text"]}" ({item["reason"]})', err=True)
    if not result["constraints"] and not result["unsupported"]:
        click.echo("nothing to change", err=True)


@click.command()
@click.argument("file", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("instruction", required=False)
@click.option("--explain", is_flag=True, help="Also print each constraint in plain words (on stderr).")
@llm_options
@click.option("--compact", is_flag=True, help="Print the JSON on one line.")
def parse(
    file: Path,
    instruction: str | None,
    explain: bool,
    compact: bool,
    **llm: Any,
) -> int:
    """Turn an instruction into constraints (JSON) without reshaping anything.

    FILE is a scene or sample JSON file; the instruction comes from INSTRUCTION, else from the file's
    "instruction" (or "instructions", a list of separate commands). Prints
    {"constraints": [...], "unsupported": [...]}. Exit status: 0 all understood, 3 some part
    unsupported, 2 bad input (unknown or ambiguous object, empty instruction).
    """
    from gelato.language import parse_instructions

    data = read_json(file)
    scene = scene_from_dict(data, source=str(file))
    texts = _instructions(data, file, instruction)
    options = language_options(**llm)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = parse_instructions(texts, scene, **options)
    for warning in caught:
        click.echo(f"gelato: warning: {warning.message}", err=True)
    click.echo(json.dumps(result, indent=None if compact else 2))
    if explain:
        _explain(result)
    return EXIT_UNSUPPORTED if result["unsupported"] else EXIT_OK
