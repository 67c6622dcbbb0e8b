"""Files that are not what they seem: devices, pipes, links (issue 8, item 3).

The size cap must hold whatever the file is: `stat` says 0 bytes for /dev/zero and a FIFO.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

EXE = str(Path(sys.executable).with_name("afford"))
KITCHEN = Path("scenes/kitchen.yaml").resolve()


def _afford(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([EXE, *args], cwd=cwd, capture_output=True, check=False, text=True, timeout=60)


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
@pytest.mark.parametrize("command", ["check", "compile", "fmt"])
def test_a_link_to_an_endless_device_is_refused_after_the_cap(tmp_path: Path, device: str, command: str) -> None:
    if not os.path.exists(device):
        pytest.skip(f"{device} does not exist on this system")
    (tmp_path / "z.yaml").symlink_to(device)
    res = _afford([command, "z.yaml"], tmp_path)
    assert res.returncode == 2, res.stderr
    assert "z.yaml:1:1: the file holds more than 1048576 bytes; a scene may be at most 1048576 bytes" in res.stderr
    assert "Traceback" not in res.stderr


def test_a_fifo_without_a_writer_reads_as_empty_and_does_not_hang(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "p.yaml")
    res = _afford(["check", "p.yaml"], tmp_path)
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr


def test_a_fifo_fed_forever_is_cut_at_the_cap(tmp_path: Path) -> None:
    fifo = tmp_path / "p.yaml"
    os.mkfifo(fifo)

    def feed() -> None:
        try:
            with open(fifo, "wb") as f:
                while True:
                    f.write(b"#" * 65536)
        except (BrokenPipeError, OSError):
            pass

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    res = _afford(["check", "p.yaml"], tmp_path)
    writer.join(10)
    assert res.returncode == 2 and "more than 1048576 bytes" in res.stderr, res.stderr


def test_a_fifo_holding_a_scene_is_read(tmp_path: Path) -> None:
    fifo = tmp_path / "p.yaml"
    os.mkfifo(fifo)
    threading.Thread(target=lambda: fifo.write_bytes(KITCHEN.read_bytes()), daemon=True).start()
    res = _afford(["check", "p.yaml"], tmp_path)
    assert res.returncode == 0 and "OK (3 objects" in res.stdout, res.stderr


def test_a_scene_of_exactly_the_cap_is_read_and_one_byte_more_is_not(tmp_path: Path) -> None:
    from afford.errors import SceneError
    from afford.scene.limits import MAX_FILE_BYTES
    from afford.scene.reader import read_capped, read_text

    text = KITCHEN.read_bytes()
    exact = tmp_path / "exact.yaml"
    exact.write_bytes(text + b"#" * (MAX_FILE_BYTES - len(text)))
    assert len(read_capped(exact, MAX_FILE_BYTES)) == MAX_FILE_BYTES
    read_text(exact)
    exact.write_bytes(exact.read_bytes() + b"#")
    with pytest.raises(SceneError, match="more than 1048576 bytes"):
        read_text(exact)
