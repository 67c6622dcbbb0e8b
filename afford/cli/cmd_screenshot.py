"""`afford screenshot`: a PNG of a viewer page, live or exported, taken in headless Chromium."""

from __future__ import annotations

from pathlib import Path

import click

from afford.untrusted.shown_name import shown


@click.command("screenshot")
@click.argument("page")
@click.option("-o", "--out", "out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="The PNG to write.")
@click.option("--size", default="1280x800", show_default=True, metavar="WxH",
              help="The page's size in pixels (the picture's).")
@click.option("--wait", type=click.FloatRange(0, 600), default=15.0, show_default=True,
              help="Seconds to let the browser draw the 3D scene once the panel is on the page "
                   "(software WebGL's first frames are slow).")
@click.option("--time", "at", type=click.FloatRange(0), default=None, metavar="T",
              help="An exported page: pause its player at T seconds before the shot.")
@click.option("--timeout", type=click.FloatRange(1, 3600), default=120.0, show_default=True,
              help="Seconds to wait for afford's panel to appear on the page.")
def screenshot_command(page: str, out: Path, size: str, wait: float, at: float | None, timeout: float) -> None:
    """Write a screenshot of PAGE: a viewer's address (http://127.0.0.1:PORT/, from `afford
    view` or `afford run --view`) or a page written by `afford view --export`.

    Needs Debian's chromium (apt-get install chromium). Chromium's own `--screenshot` shoots
    before the page has drawn anything and `--virtual-time-budget` never returns on a viewer
    page; this drives it over the DevTools protocol, waits for afford's panel, then --wait
    seconds, and prints the time and state the panel showed.

    \b
    Exit codes: 0 written, 2 bad input (page, options, no chromium), 1 internal fault.
    \b
    Examples:
      afford view scenes/kitchen.yaml --log log.csv --export kitchen.html
      afford screenshot kitchen.html --time 2.5 -o kitchen.png
      afford screenshot http://127.0.0.1:8080/ -o live.png
    """
    from afford.viewer.page_shot import shoot

    try:
        width, height = (int(v) for v in size.lower().split("x"))
    except ValueError:
        raise click.BadParameter(f"{size!r}; give WIDTHxHEIGHT, e.g. 1280x800", param_hint="--size") from None
    if not (200 <= width <= 4096 and 200 <= height <= 4096):
        raise click.BadParameter(f"{size!r}; each side 200..4096 pixels", param_hint="--size")
    shot = shoot(page, out, width, height, wait, at, timeout)
    click.echo(f"wrote {shown(shot.path)} ({shot.width} x {shot.height}): t = {shot.time} s, "
               f"state {shot.state}")
