"""Getting a supervisor spec dict from what a caller has: a dict, a Scene, or a file."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

from afford.errors import DataError

if TYPE_CHECKING:
    from afford.scene.model import Scene


def load_spec(source: Any) -> dict[str, Any]:
    """The supervisor spec dict (docs/artefacts.md) of `source`.

    Args:
        source: a spec dict; a `SupervisorSpec` (anything with `to_dict()`); an
            `afford.scene.model.Scene`; or a path to a `supervisor.json`, a generated
            `supervisor.py` (its `SPEC`), or a scene file (`.yaml`, `.yml`, `.afford`).

    Raises:
        DataError: an unreadable or malformed file; SceneError: an invalid scene.
    """
    if isinstance(source, Mapping):
        return dict(source)
    if hasattr(source, "to_dict"):
        spec: dict[str, Any] = source.to_dict()
        return spec
    from afford.scene.model import Scene

    if isinstance(source, Scene):
        return _compile(source)
    path = Path(source)
    if not path.is_file():
        raise DataError("no such file", file=str(path))
    if path.suffix == ".json":
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
            raise DataError(f"not a supervisor JSON file ({e})", file=str(path)) from None
        if not isinstance(data, dict):
            raise DataError("a supervisor JSON file holds one object", file=str(path))
        return data
    if path.suffix == ".py":
        # A generated module: its header names its source; it exposes SPEC (a dict).
        found = importlib.util.spec_from_file_location("_afford_generated_supervisor", path)
        if found is None or found.loader is None:
            raise DataError("cannot import this module", file=str(path))
        module = importlib.util.module_from_spec(found)
        found.loader.exec_module(module)
        data = getattr(module, "SPEC", None)
        if not isinstance(data, Mapping):
            raise DataError("the module has no SPEC dict", file=str(path))
        return dict(data)
    import afford

    return _compile(afford.load_scene(str(path)))


def _compile(scene: Scene) -> dict[str, Any]:
    import afford

    graph = afford.build_graph(scene)
    spec: dict[str, Any] = afford.compile_supervisor(graph, scene).to_dict()
    return spec
