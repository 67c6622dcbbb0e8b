"""The compile pipeline: scene file -> artefacts on disk, or a check that they are current."""

from __future__ import annotations

import difflib
import os
import stat
from dataclasses import dataclass
from pathlib import Path

from afford.compiler.affordance_graph import build_graph
from afford.compiler.emit import ARTEFACTS, artefacts
from afford.compiler.supervisor_rules import compile_supervisor
from afford.errors import CheckFailed, Diagnostic, InputError
from afford.scene.limits import MAX_EDGES
from afford.scene.model import Scene
from afford.scene.reader import load_scene_with_warnings
from afford.spec.supervisor_spec import SupervisorSpec
from afford.untrusted.shown_name import shown


@dataclass(frozen=True)
class CompileResult:
    scene: Scene
    spec: SupervisorSpec
    files: dict[str, str]
    out_dir: Path
    warnings: tuple[Diagnostic, ...]


def display_path(path: str | Path) -> str:
    """The path as headers show it: relative to the working folder when inside it, posix."""
    p = Path(path)
    if p.is_absolute():
        try:
            p = p.relative_to(Path.cwd())
        except ValueError:
            pass
    return p.as_posix()


def compile_scene(path: str | Path, out_dir: str | Path | None = None, max_edges: int = MAX_EDGES) -> CompileResult:
    """Parse, validate and compile a scene; nothing is written (see `write` and `check`).

    A scene expanding into more than `max_edges` affordance edges is a SceneError.
    """
    scene, warnings = load_scene_with_warnings(display_path(path), max_edges)
    graph = build_graph(scene, max_edges)
    spec = compile_supervisor(graph, scene)
    out = Path(out_dir) if out_dir is not None else Path("generated") / scene.name
    return CompileResult(scene, spec, artefacts(scene, graph, spec), out, tuple(warnings))


def write(result: CompileResult) -> list[Path]:
    """Replace the output folder as a whole: a reader (or a kill -9) never sees a mix of
    old and new artefacts. InputError when the folder cannot or must not be replaced."""
    from afford.outputs import replace_folder

    return replace_folder(result.out_dir, result.files, ARTEFACTS)


def check(result: CompileResult) -> None:
    """Raise CheckFailed, with a unified diff, when the folder differs from a fresh compile.

    Bytes are compared (CRLF line ends or another encoding are stale); an artefact that is
    a folder, a device or unreadable is an InputError (exit 2), a missing one is stale.
    """
    diffs = []
    for name in ARTEFACTS:
        target = result.out_dir / name
        want = result.files[name].encode("utf-8")
        have = _read_artefact(target, 2 * len(want))  # room for CRLF line ends, to say so
        if have is None:
            diffs.append(f"{target}: missing")
        elif have != want:
            diffs.append(_describe_difference(target, have, want))
    if diffs:
        source = result.scene.source
        raise CheckFailed("\n".join(diffs) + f"\n{result.out_dir} is not current; run: afford compile {source}" + (
            f" -o {result.out_dir}" if result.out_dir != Path("generated") / result.scene.name else ""))


def _read_artefact(target: Path, size: int) -> bytes | None:
    """The artefact's bytes (at most `size` + 1 of them), None when missing; InputError if unreadable."""
    from afford.scene.reader import read_capped

    fix = f"remove it and run: afford compile (see {shown(target.parent)}/supervisor.py's header)"
    try:
        mode = os.stat(target).st_mode
        if not stat.S_ISREG(mode):
            what = "a folder" if stat.S_ISDIR(mode) else "not a regular file"
            raise InputError(f"{shown(target)}: is {what}, not an artefact; {fix}")
        return read_capped(target, size)
    except FileNotFoundError:
        return None
    except OSError as err:
        raise InputError(f"{shown(target)}: cannot read ({err.strerror or err}); make it readable, or {fix}") from None


def _describe_difference(target: Path, have: bytes, want: bytes) -> str:
    if have.replace(b"\r\n", b"\n") == want:
        return f"{target}: has CRLF line ends; afford writes LF (\\n) only"
    if len(have) > len(want):
        return f"{target}: is longer than the compiled artefact ({len(want)} bytes)"
    try:
        text = have.decode("utf-8")
    except UnicodeDecodeError as err:
        return f"{target}: is not UTF-8 (byte {err.start}); afford writes UTF-8"
    diff = difflib.unified_diff(text.splitlines(True), want.decode("utf-8").splitlines(True),
                                f"{target} (on disk)", f"{target} (compiled)", n=2)
    return "".join(list(diff)[:200]).rstrip("\n")
