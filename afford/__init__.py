"""afford: from a declarative scene to the supervisor of an assisted teleoperation system.

>>> import afford
>>> scene = afford.load_scene("scenes/kitchen.yaml")          # doctest: +SKIP
>>> graph = afford.build_graph(scene)                          # doctest: +SKIP
>>> spec = afford.compile_supervisor(graph, scene)             # doctest: +SKIP
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# Public names, imported on first use so that `import afford` stays light (no CasADi,
# pinocchio or scikit-learn until a run-time name is touched).
_EXPORTS = {
    "load_scene": "afford.source",
    "loads_scene": "afford.source",
    "load_scene_with_warnings": "afford.source",
    "build_graph": "afford.graph",
    "compile_supervisor": "afford.fsm",
    "SupervisorSpec": "afford.fsm",
    "compile_scene": "afford.compile",
    "artefacts": "afford.emit",
    "graph_json": "afford.emit",
    "graph_dot": "afford.emit",
    "supervisor_json": "afford.emit",
    "supervisor_py": "afford.emit",
    "build_machine": "afford.machine",
    "scene_schema": "afford.schema",
    "to_yaml": "afford.writers",
    "to_afford": "afford.writers",
    "Supervisor": "afford.runtime.supervisor",
    "export_graph": "afford.viz",
    "export_fsm": "afford.viz",
    "AffordError": "afford.errors",
    "InputError": "afford.errors",
    "SceneError": "afford.errors",
    "DataError": "afford.errors",
    "IKError": "afford.errors",
    "Diagnostic": "afford.errors",
    "Span": "afford.errors",
    "Scene": "afford.model",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'afford' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return __all__
