"""The compile pipeline: scene file -> artefacts on disk, or a check that they are current."""

from __future__ import annotations

import difflib
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

from afford.compiler.emit import ARTEFACTS, artefacts
from afford.errors import CheckFailed, Diagnostic
from afford.compiler.supervisor_rules import compile_supervisor
from afford.spec.supervisor_spec import SupervisorSpec
from afford.compiler.affordance_graph import build_graph
from afford.scene.model import Scene
from afford.scene.reader import load_scene_with_warnings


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


def compile_scene(path: str | Path, out_dir: str | Path | None = None) -> CompileResult:
    """Parse, validate and compile a scene; nothing is written (see `write` and `check`)."""
    scene, warnings = load_scene_with_warnings(display_path(path))
    graph = build_graph(scene)
    spec = compile_supervisor(graph, scene)
    out = Path(out_dir) if out_dir is not None else Path("generated") / scene.name
    return CompileResult(scene, spec, artefacts(scene, graph, spec), out, tuple(warnings))


def write(result: CompileResult) -> list[Path]:
    """Write every artefact; each file is replaced atomically, so a reader never sees half a file."""
    result.out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in result.files.items():
        target = result.out_dir / name
        fd, tmp = tempfile.mkstemp(dir=result.out_dir, prefix=f".{name}.")
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, target)
        written.append(target)
    return written


def check(result: CompileResult) -> None:
    """Raise CheckFailed, with a unified diff, when the folder differs from a fresh compile."""
    diffs = []
    for name in ARTEFACTS:
        target = result.out_dir / name
        want = result.files[name]
        try:
            have = target.read_text(encoding="utf-8")
        except FileNotFoundError:
            diffs.append(f"{target}: missing")
            continue
        if have != want:
            diff = difflib.unified_diff(have.splitlines(True), want.splitlines(True), f"{target} (on disk)", f"{target} (compiled)", n=2)
            diffs.append("".join(list(diff)[:200]).rstrip("\n"))
    if diffs:
        source = result.scene.source
        raise CheckFailed("\n".join(diffs) + f"\n{result.out_dir} is not current; run: afford compile {source}" + (
            f" -o {result.out_dir}" if result.out_dir != Path("generated") / result.scene.name else ""))
