"""``gelato schema``: print the constraints' JSON Schema (what the LLM backend asks for)."""

from __future__ import annotations

import json

import click

from gelato.constraints import constraint_json_schema


@click.command()
@click.option("--item", is_flag=True, help='Schema of one constraint instead of {"constraints": [...]}.')
def schema(item: bool) -> int:
    """Print the JSON Schema of the constraint records."""
    click.echo(json.dumps(constraint_json_schema(as_list=not item), indent=2))
    return 0
