"""`afford scenes`: the scenes and recordings shipped with afford, where they are, and a copy."""

from __future__ import annotations

from pathlib import Path

import click

from afford.untrusted import shown


@click.command("scenes")
@click.option("--copy", "copy_to", metavar="DIR", type=click.Path(file_okay=False, path_type=Path),
              help="Copy them into DIR (created): the scenes in DIR/, the recordings in DIR/recordings/.")
@click.option("--force", is_flag=True, help="With --copy: replace files of DIR that differ from the shipped ones.")
def scenes_command(copy_to: Path | None, force: bool) -> None:
    """List the scenes and recordings shipped with afford, with their paths as installed.

    Every command takes these paths, from any folder. --copy DIR copies them out to edit
    them. A file already in DIR with the same bytes is left as it is; one that differs is
    refused (exit 2, nothing copied) unless --force replaces it.

    \b
    Exit codes: 0 done, 2 bad input (DIR is a file, a file of DIR differs), 1 internal fault.
    \b
    Examples:
      afford scenes
      afford scenes --copy my-scenes && afford compile my-scenes/kitchen.yaml
    """
    from afford.data import bundled_recordings, bundled_scenes

    shipped = [(p, p.name) for p in bundled_scenes()] + [(p, f"recordings/{p.name}") for p in bundled_recordings()]
    if copy_to is None:
        width = max(len(name) for _, name in shipped)
        for path, name in shipped:
            click.echo(f"{name:<{width}}  {shown(path)}")
        return
    written = _copy(shipped, copy_to, force)
    for target in written:
        click.echo(f"wrote {shown(target)}")
    if not written:
        click.echo(f"{shown(copy_to)} has them all already; nothing written")


def _copy(shipped: list[tuple[Path, str]], out: Path, force: bool) -> list[Path]:
    from afford.errors import InputError
    from afford.outputs.file_write import write_output_file
    from afford.untrusted import cannot_write

    data = {name: path.read_bytes() for path, name in shipped}
    differ = [name for name in data if (out / name).is_file() and (out / name).read_bytes() != data[name]]
    if differ and not force:
        raise InputError(f"{shown(out)}: {', '.join(differ)} already there and different from the shipped "
                         "ones; give another folder, or --force to replace them")
    written = []
    for path, name in shipped:
        target = out / name
        if target.is_file() and target.read_bytes() == data[name]:
            continue
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise InputError(f"{shown(target.parent)}: {cannot_write(e)}") from None
        written.append(write_output_file(target, data[name], inputs=[path]))
    return written
