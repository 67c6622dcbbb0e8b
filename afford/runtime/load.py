"""Getting a supervisor spec dict from what a caller has: a dict, a Scene, or a file."""

from __future__ import annotations

import ast
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

from afford.errors import DataError
from afford.scene.limits import MAX_EDGES
from afford.untrusted import parse_json, read_bounded, read_json

MAX_SPEC_BYTES = 64 << 20  # supervisor.json of the largest scene the compiler accepts is far smaller

if TYPE_CHECKING:
    from afford.scene.model import Scene
    from afford.spec.supervisor_spec import SupervisorSpec


def load_spec(source: Any, max_edges: int = MAX_EDGES) -> dict[str, Any]:
    """The supervisor spec dict (docs/artefacts.md) of `source`.

    Args:
        source: a spec dict; a `SupervisorSpec` (anything with `to_dict()`); an
            `afford.scene.model.Scene`; or a path to a `supervisor.json`, a generated
            `supervisor.py` (its `SPEC`, read without running the module), or a scene file
            (`.yaml`, `.yml`, `.afford`).
        max_edges: a scene (file or Scene) that expands into more affordance edges is a
            SceneError (afford.scene.limits.MAX_EDGES; compiled artefacts are not re-counted).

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
        return _compile(source, max_edges)
    path = Path(source)
    if not path.is_file():
        raise DataError("no such file; give a scene file, a supervisor.json or a generated supervisor.py", file=str(path))
    if path.suffix == ".json":
        data = read_json(path, MAX_SPEC_BYTES)
        if not isinstance(data, dict):
            raise DataError("a supervisor JSON file holds one object; give the supervisor.json from `afford compile`", file=str(path))
        return data
    if path.suffix == ".py":
        return _generated_spec(path)
    import afford

    return _compile(afford.load_scene(str(path), max_edges), max_edges)


def _compile(scene: Scene, max_edges: int) -> dict[str, Any]:
    import afford

    graph = afford.build_graph(scene, max_edges)
    spec: SupervisorSpec = afford.compile_supervisor(graph, scene)  # afford's names are lazy (Any)
    return spec.to_dict()


def _generated_spec(path: Path) -> dict[str, Any]:
    """SPEC of a generated module, read from its source: `SPEC = json.loads('...')`.

    The module is never imported: a supervisor.py given to `simulate` is data, and running
    it would run whatever it holds. Its source is decoded as UTF-8 whatever it declares.
    """
    raw = read_bounded(path, MAX_SPEC_BYTES + (1 << 20))
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise DataError(f"not UTF-8 text (byte {e.start}); expected a supervisor.py from `afford compile`", file=str(path)) from None
    try:
        tree = ast.parse(text, filename=str(path))
    except SyntaxError as e:
        raise DataError(f"not a Python module ({e.msg}); expected a supervisor.py from `afford compile`",
                        file=str(path), line=e.lineno or 1, col=e.offset or 1) from None
    except (RecursionError, MemoryError, ValueError):
        raise DataError("not a Python module afford can read; expected a supervisor.py from `afford compile`",
                        file=str(path)) from None
    for node in tree.body:
        if (isinstance(node, ast.Assign) and len(node.targets) == 1
                and isinstance(node.targets[0], ast.Name) and node.targets[0].id == "SPEC"):
            v = node.value
            if (isinstance(v, ast.Call) and len(v.args) == 1 and not v.keywords
                    and isinstance(v.func, ast.Attribute) and v.func.attr == "loads"
                    and isinstance(v.func.value, ast.Name) and v.func.value.id == "json"
                    and isinstance(v.args[0], ast.Constant) and isinstance(v.args[0].value, str)):
                literal = v.args[0]
                try:
                    data = parse_json(str(literal.value), str(path))
                except DataError as e:  # its place in the string literal is not one in the file
                    raise DataError(f"in SPEC's JSON string: {e.message}", file=str(path),
                                    line=literal.lineno, col=literal.col_offset + 1) from None
                if isinstance(data, dict):
                    return data
            raise DataError("SPEC is not `json.loads('...')` of one JSON object; expected a "
                            "supervisor.py from `afford compile`", file=str(path),
                            line=node.lineno, col=node.col_offset + 1)
    raise DataError("the module has no SPEC; expected a supervisor.py from `afford compile`", file=str(path))
