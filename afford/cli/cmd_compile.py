"""`afford compile` and `afford check`."""

from __future__ import annotations

from pathlib import Path

import click

from afford.cli.common import count_line, max_edges_option, print_warnings
from afford.errors import SceneError
from afford.untrusted.shown_name import shown, terminal_safe


@click.command("compile")
@click.argument("scene", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--out", "out_dir", metavar="FOLDER",
              help="Output folder, replaced as a whole (default: generated/<scene name>/).")
@click.option("--check", is_flag=True, help="Write nothing; fail with a diff if the folder is not what compiling gives.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but warnings and errors.")
@max_edges_option
def compile_command(scene: Path, out_dir: str | None, check: bool, quiet: bool, max_edges: int) -> None:
    """Compile SCENE (.yaml or .afford) into graph.json, graph.dot, supervisor.json and supervisor.py.

    \b
    Exit codes: 0 compiled (warnings on stderr), 2 invalid scene (errors on stderr,
    nothing written), 3 with --check when the folder is stale, 1 internal fault.
    \b
    Examples:
      afford compile scenes/kitchen.yaml
      afford compile scenes/workshop.afford -o /tmp/out
      afford compile --check scenes/kitchen.yaml
    """
    from afford.compiler import pipeline
    from afford.outputs import refuse_empty

    refuse_empty(out_dir)
    result = pipeline.compile_scene(scene, out_dir, max_edges)
    print_warnings(result.warnings)
    if check:
        pipeline.check(result)
        if not quiet:
            click.echo(f"{shown(result.out_dir)}: current")
        return
    paths = pipeline.write(result)
    if not quiet:
        spec = result.spec
        click.echo(f"{shown(scene)}: {len(spec.states)} states, {len(spec.transitions)} transitions -> {shown(result.out_dir)}/")
        for p in paths:
            click.echo(f"  {shown(p)}")


@click.command("check")
@click.argument("scenes", nargs=-1, required=True, type=click.Path(dir_okay=False, path_type=Path))
@max_edges_option
def check_command(scenes: tuple[Path, ...], max_edges: int) -> None:
    """Validate SCENES; write nothing. Every problem of every file is reported.

    \b
    Exit codes: 0 all valid, 2 any invalid, 1 internal fault.
    """
    from afford.scene.reader import load_scene_with_warnings

    failed: list[SceneError] = []
    for path in scenes:
        try:
            scene, warnings = load_scene_with_warnings(path, max_edges)
        except SceneError as err:
            failed.append(err)
            for d in err.diagnostics:
                click.echo(terminal_safe(str(d)), err=True)
            continue
        print_warnings(warnings)
        n = sum(len(o.node_ids()) for o in scene.objects)
        click.echo(f"{shown(path)}: OK ({len(scene.objects)} objects, {n} nodes)")
    if failed:
        count = sum(1 for e in failed for d in e.diagnostics if d.severity == "error")
        raise _Failed(count, len(failed))


class _Failed(click.ClickException):
    exit_code = 2

    def __init__(self, errors: int, files: int):
        super().__init__(count_line(errors, files))

    def show(self, file=None) -> None:  # the plain closing line, not click's "Error: "
        click.echo(self.message, err=True)
