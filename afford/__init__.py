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
    "load_scene": "afford.scene.reader",
    "loads_scene": "afford.scene.reader",
    "load_scene_with_warnings": "afford.scene.reader",
    "build_graph": "afford.compiler.affordance_graph",
    "compile_supervisor": "afford.compiler.supervisor_rules",
    "SupervisorSpec": "afford.spec.supervisor_spec",
    "compile_scene": "afford.compiler.pipeline",
    "artefacts": "afford.compiler.emit",
    "graph_json": "afford.compiler.emit",
    "graph_dot": "afford.compiler.emit",
    "supervisor_json": "afford.compiler.emit",
    "supervisor_py": "afford.compiler.emit",
    "build_machine": "afford.spec.machine",
    "scene_schema": "afford.scene.schema",
    "to_yaml": "afford.scene.writers",
    "to_afford": "afford.scene.writers",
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
    "Scene": "afford.scene.model",
    "bundled_scene": "afford.data",
    "bundled_recording": "afford.data",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'afford' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return __all__
