"""Scenes for the viz tests, compiled by afford itself: the kitchen, a lock-and-drawer scene, larger ones."""

from __future__ import annotations

import networkx as nx
import yaml

import afford


def scene_text(robot: str, actions: list[str], objects: list[dict], scene: str = "test",
               regions: dict[str, list[float]] | None = None) -> str:
    """A scene file (YAML) for the objects: dicts of name, actions, slots and optionally
    states {state: (actions, slots)}; `regions` maps a slot label to a region size (else a funnel)."""
    regions = regions or {}

    def slot(label: str) -> dict:
        if label in regions:
            return {"name": label, "region": {"center": [0, 0, 0.1], "size": regions[label]}}
        return {"name": label, "approach": {"point": [0, 0, 0.05], "axis": [0, 0, 1], "radius": 0.10, "depth": 0.40}}

    out = []
    for i, o in enumerate(objects):
        d: dict = {"name": o["name"], "pose": {"position": [0.5 + 0.05 * i, -0.3 + 0.1 * i, 0.0]}}
        if o.get("actions"):
            d["actions"] = list(o["actions"])
        if o.get("slots"):
            d["slots"] = [slot(s) for s in o["slots"]]
        if o.get("states"):
            d["initial"] = next(iter(o["states"]))
            shared = set(o.get("slots") or ())  # a label given for the object is not repeated per state
            d["states"] = {st: {**({"actions": list(sa)} if sa else {}),
                                **({"slots": [slot(s) for s in ss if s not in shared]}
                                   if set(ss) - shared else {})}
                           for st, (sa, ss) in o["states"].items()}
        out.append(d)
    doc = {"afford": 1, "scene": scene, "robot": {"name": robot, "arm": "left", "actions": list(actions)},
           "objects": out}
    return yaml.safe_dump(doc, sort_keys=False)


def _scene(robot: str, actions: list[str], objects: list[dict], scene: str, regions=None):
    return afford.loads_scene(scene_text(robot, actions, objects, scene, regions), f"{scene}.yaml")[0]


def make_graph(robot: str, actions: list[str], objects: list[dict], scene: str = "test") -> nx.MultiDiGraph:
    """The affordance graph of the objects, built by afford's own compiler."""
    return afford.build_graph(_scene(robot, actions, objects, scene))


def make_spec_of(robot: str, actions: list[str], objects: list[dict], scene: str = "test",
                 regions: dict[str, list[float]] | None = None) -> dict:
    """The supervisor of the objects, built by afford's own compiler."""
    sc = _scene(robot, actions, objects, scene, regions)
    return afford.compile_supervisor(afford.build_graph(sc), sc).to_dict()


KITCHEN = [
    {"name": "pot", "slots": ["cover", "fill"]},
    {"name": "lid", "actions": ["cover"], "slots": ["grasp"]},
    {"name": "scoop", "actions": ["fill"], "slots": ["grasp"]},
]


def kitchen() -> nx.MultiDiGraph:
    """The paper's kitchen: baxter grasps lid and scoop; lid covers the pot, scoop fills it."""
    return make_graph("baxter", ["grasp"], KITCHEN, scene="kitchen")


def kitchen_spec() -> dict:
    return make_spec_of("baxter", ["grasp"], KITCHEN, "kitchen", {"fill": [0.12, 0.12, 0.08]})


def lock_scene() -> nx.MultiDiGraph:
    """The kitchen plus a key that opens a stateful lock and a drawer the robot pulls or pushes."""
    return make_graph("baxter", ["grasp", "pull", "push"], LOCK, scene="lockkey")


def lock_spec() -> dict:
    return make_spec_of("baxter", ["grasp", "pull", "push"], LOCK, "lockkey")


LOCK = [
    {"name": "pot", "slots": ["cover", "fill"]},
    {"name": "lid", "actions": ["cover"], "slots": ["grasp"]},
    {"name": "scoop", "actions": ["fill"], "slots": ["grasp"]},
    {"name": "key", "actions": ["unlock", "lock"], "slots": ["grasp"]},
    {"name": "lock", "states": {"closed": ((), ["unlock"]), "open": ((), ["lock"])}},
    {"name": "drawer", "states": {"closed": ((), ["pull"]), "open": ((), ["push"]), "half": ((), ["pull", "push"])}},
]


def twenty() -> nx.MultiDiGraph:
    """About 20 nodes: tools that act on containers, two stateful objects."""
    tools = [("ladle", ["pour", "stir"]), ("spoon", ["stir", "fill"]), ("lid", ["cover"]),
             ("cup", ["pour", "fill"]), ("knife", ["cut"]), ("key", ["unlock", "lock"]),
             ("sponge", ["wipe"]), ("tongs", ["flip"])]
    targets = [("pot", ["cover", "stir", "fill", "pour"]), ("pan", ["flip", "stir", "cover"]),
               ("board", ["cut", "wipe"]), ("bowl", ["fill", "pour", "stir"]), ("sink", ["wipe"]),
               ("plate", ["flip", "wipe"])]
    objects = [{"name": n, "actions": a, "slots": ["grasp"]} for n, a in tools]
    objects += [{"name": n, "slots": s} for n, s in targets]
    objects.append({"name": "lock", "states": {"closed": ((), ["unlock"]), "open": ((), ["lock"])}})
    objects.append({"name": "oven", "states": {"off": ((), ["press"]), "on": ((), ["press", "wipe"])}})
    return make_graph("baxter", ["grasp", "press"], objects, scene="twenty")


def thirty_spec() -> dict:
    """A 30-state supervisor: 5 graspable tools, 19 interactions."""
    tools = [("ladle", ["pour", "stir"]), ("spoon", ["stir", "fill"]), ("lid", ["cover"]),
             ("cup", ["pour", "fill"]), ("knife", ["cut"])]
    targets = [("pot", ["cover", "stir", "fill", "pour"]), ("pan", ["stir", "cover"]),
               ("board", ["cut"]), ("bowl", ["fill", "pour", "stir"]), ("jar", ["fill", "cut", "pour"])]
    objects = [{"name": n, "actions": a, "slots": ["grasp"]} for n, a in tools]
    objects += [{"name": n, "slots": s} for n, s in targets]
    return make_spec_of("baxter", ["grasp"], objects, "thirty", {"fill": [0.1, 0.1, 0.05]})
