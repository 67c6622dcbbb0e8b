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


def bundled_scenes() -> list[Path]:
    """The scenes shipped with afford (`afford scenes` lists them), sorted by name."""
    from afford.scene.reader import DSL_SUFFIXES, YAML_SUFFIXES

    return sorted(p for p in _scenes().iterdir() if p.name.endswith(YAML_SUFFIXES + DSL_SUFFIXES) and p.is_file())


def bundled_recordings() -> list[Path]:
    """The operator and skeleton recordings shipped with afford, sorted by name."""
    folder = _scenes() / "recordings"
    return sorted(p for p in folder.iterdir() if p.suffix == ".csv" and p.is_file()) if folder.is_dir() else []


def bundled_scene(name: str = KITCHEN) -> Path:
    """The path of a scene shipped with afford, wherever it is installed, e.g.
    `afford.load_scene(afford.bundled_scene("kitchen.yaml"))` from any folder.

    `name` is a file name that `afford scenes` lists; any other raises InputError naming them.
    """
    return _one_of(name, bundled_scenes(), "scene")


def _one_of(name: str, shipped: list[Path], what: str) -> Path:
    for path in shipped:
        if path.name == name:
            return path
    from afford.errors import InputError
    from afford.untrusted.shown_name import shown

    raise InputError(f"{shown(name)}: no such {what} ships with afford; the bundled ones are "
                     f"{', '.join(p.name for p in shipped)} (`afford scenes` lists them)")


def kitchen_scene(robot: str | None = None) -> Path:
    """scenes/kitchen.yaml (the paper's), or the kitchen laid out for `robot`, of the working
    folder when it has one (a checkout, as the README runs the commands), else the bundled copy:
    the kitchen's commands run from any folder.

    Raises:
        InputError: no kitchen ships for that robot (the message lists the robots that have one).
    """
    shipped = kitchens() if robot is not None else {}
    name = KITCHEN if robot is None else shipped.get(robot)
    if name is None:
        from afford.errors import InputError
        from afford.untrusted.shown_name import shown

        raise InputError(f"no kitchen ships for robot {shown(str(robot))}; the robots with one: "
                         f"{', '.join(sorted(shipped))} (or give --scene)")
    local = Path("scenes") / name
    return local if local.is_file() else bundled_scene(name)


def kitchens() -> dict[str, str]:
    """Robot name -> the file name of the bundled kitchen laid out for it (the paper's first)."""
    import yaml

    out: dict[str, str] = {}
    for path in bundled_scenes():
        if path.name == KITCHEN or (path.stem.startswith("kitchen_") and path.suffix == ".yaml"
                                    and not path.stem.startswith("kitchen_physics")):
            robot = (yaml.safe_load(path.read_text(encoding="utf-8")) or {}).get("robot", {}).get("name")
            if isinstance(robot, str):
                out.setdefault(robot, path.name)
    return out


def bundled_recording(name: str) -> Path:
    """The path of an operator or skeleton recording shipped with afford (`afford scenes`
    lists them); any other name raises InputError naming them."""
    return _one_of(name, bundled_recordings(), "recording")
