"""Files shipped inside the package, found wherever afford is installed.

The trained intention model lives here; the paper's kitchen scene and its operator
recordings are the repository's `scenes/` folder, shipped as the package `afford.scenes`
(pyproject.toml maps it), so a wheel run from any folder has them.
"""

from __future__ import annotations

import importlib.util
from importlib.resources import files
from pathlib import Path

KITCHEN = "kitchen.yaml"
_CHECKOUT_SCENES = Path(__file__).resolve().parents[2] / "scenes"


def _scenes() -> Path:
    # An installed wheel has afford.scenes; an editable install or a checkout has only the
    # repository's scenes/ beside the package (setuptools' editable finder maps top-level names).
    # afford.scenes holds only data (no __init__.py): its folder is the spec's search location.
    try:
        spec = importlib.util.find_spec("afford.scenes")
    except ModuleNotFoundError:
        spec = None
    if spec is None or not spec.submodule_search_locations:
        return _CHECKOUT_SCENES
    return Path(next(iter(spec.submodule_search_locations)))


def data_file(name: str) -> Path:
    """A file of `afford/data/` (the shipped intention model)."""
    return Path(str(files("afford.data").joinpath(name)))


def bundled_scene(name: str = KITCHEN) -> Path:
    """A scene of the repository's `scenes/` folder, as installed."""
    return _scenes() / name


def kitchen_scene() -> Path:
    """scenes/kitchen.yaml of the working folder when it has one (a checkout, as the README
    runs the commands), else the bundled copy: the kitchen's commands run from any folder."""
    local = Path("scenes") / KITCHEN
    return local if local.is_file() else bundled_scene()


def bundled_recording(name: str) -> Path:
    """An operator or skeleton recording of `scenes/recordings/`, as installed."""
    return _scenes() / "recordings" / name
