"""`afford fmt` and `afford schema`."""

from __future__ import annotations

import json
from pathlib import Path

import click


@click.command("fmt")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--to", "target", type=click.Choice(["yaml", "afford"]),
              help="Syntax to print (default: the file's own, normalised).")
@click.option("-o", "--out", metavar="FILE", help="Write to a file instead of stdout (replaced atomically; never the scene itself).")
def fmt_command(scene: Path, target: str | None, out: str | None) -> None:
    """Print SCENE in YAML or the .afford syntax, without loss.

    Lengths and angles are written in the scene's own units (its `units:`, e.g. cm and
    deg; metres and radians without one); converting back gives an equal scene.
    Comments are not carried over.

    \b
    Examples:
      afford fmt scenes/kitchen.yaml --to afford > kitchen.afford
      afford fmt scenes/workshop.afford --to yaml
    """
    from afford.outputs import refuse_empty, refuse_inputs, write_output_file
    from afford.scene.reader import load_scene
    from afford.scene.writers import to_afford, to_yaml

    if out is not None:
        refuse_empty(out)
        refuse_inputs(out, [scene])
    model = load_scene(scene)
    if target is None:
        target = "afford" if scene.suffix == ".afford" else "yaml"
    text = to_afford(model) if target == "afford" else to_yaml(model)
    if out is None:
        click.echo(text, nl=False)
    else:
        write_output_file(out, text.encode("utf-8"), [scene])
        click.echo(f"wrote {out}", err=True)


@click.command("schema")
def schema_command() -> None:
    """Print the JSON Schema of scene format 1 (for editors' completion and checks).

    \b
    Example (VS Code with the YAML extension):
      afford schema > .vscode/afford-scene.schema.json
    """
    from afford.scene.schema import scene_schema

    click.echo(json.dumps(scene_schema(), indent=2))
