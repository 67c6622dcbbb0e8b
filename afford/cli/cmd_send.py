"""`afford send`: an example tracker sending the hand to `afford run --input udp://…`."""

from __future__ import annotations

from pathlib import Path

import click


@click.command("send")
@click.option("--to", "to", required=True, metavar="udp://HOST:PORT",
              help="Where `afford run --input udp://HOST:PORT` listens.")
@click.option("--replay", "replay", type=click.Path(dir_okay=False, path_type=Path), default=None,
              metavar="FILE.csv", help="Send an operator or skeleton recording, at its own times.")
@click.option("--circle", "circle", is_flag=True, help="Send a hand drawing a 5 cm circle (no file needed).")
@click.option("--seconds", type=click.FloatRange(min=0.0), default=None, help="Stop after this long [s].")
@click.option("--key", "key", type=click.Path(dir_okay=False, path_type=Path), default=None, metavar="FILE",
              help="Sign every datagram with the key in FILE (the one given to `afford run --key`).")
def send_command(to: str, replay: Path | None, circle: bool, seconds: float | None, key: Path | None) -> None:
    """Send hand samples to a live `afford run`, one JSON datagram each (docs/live.md).

    Each sample goes at its own time, its t the Unix time of sending; with --key, each
    datagram is the message, a newline and its HMAC-SHA256 in hex.

    \b
    Examples:
      afford send --to udp://127.0.0.1:5005 --circle
      afford send --to udp://robot-pc.local:5005 --key afford.key --replay scenes/recordings/kitchen_operator.csv
    """
    from afford.errors import InputError
    from afford.live import udp_sender
    from afford.live.udp_key import read_key

    if (replay is None) == (not circle):
        raise InputError("give one of --replay FILE.csv or --circle")
    secret = None if key is None else read_key(key)
    samples = udp_sender.replay_rows(replay) if replay is not None else udp_sender.circle()
    n = udp_sender.send(to, samples, seconds, key=secret)
    click.echo(f"sent {n} samples to {to}" + (" (signed)" if secret is not None else ""))
