"""Hand-built affordance graphs and supervisor specs: examples for the viz tests and demos.

"""

from __future__ import annotations

import networkx as nx

FUNNEL = {"type": "funnel", "radius": 0.10, "depth": 0.40}


def make_graph(robot: str, actions: list[str], objects: list[dict], scene: str = "test") -> nx.MultiDiGraph:
    """objects: dicts of name, actions, slots and optionally states {state: (actions, slots)}."""
    g = nx.MultiDiGraph(scene=scene)
    g.add_node(robot, kind="robot", object=robot, state=None, position=[0.0, 0.0, 0.0])
    acts = {robot: list(actions)}
    slots = {robot: []}
    for i, o in enumerate(objects):
        pos = [0.5 + 0.05 * i, -0.3 + 0.1 * i, 0.0]
        for state, (sa, ss) in (o.get("states") or {None: ((), ())}).items():
            nid = o["name"] if state is None else f"{o['name']}.{state}"
            g.add_node(nid, kind="object", object=o["name"], state=state, position=pos)
            acts[nid] = list(o.get("actions", ())) + list(sa)
            slots[nid] = list(o.get("slots", ())) + list(ss)
    for a in g.nodes:
        for b in g.nodes:
            if a != b:
                for label in acts[a]:
                    if label in slots[b]:
                        g.add_edge(a, b, key=label, label=label)
    return g


def make_spec(graph: nx.MultiDiGraph, regions: dict[str, list[float]] | None = None) -> dict:
    """The supervisor of a graph; `regions` maps a label to a region size (else a funnel)."""
    regions = regions or {}
    robot = next(n for n, a in graph.nodes(data=True) if a["kind"] == "robot")
    states = [{"name": "FREE_MOTION", "kind": "free_motion", "object": None, "target": None,
               "label": None, "constraint": None}]
    trans = []

    def constraint(label, node):
        if label in regions:
            return {"type": "region", "node": node, "label": label, "size": regions[label]}
        return dict(FUNNEL, node=node, label=label)

    held = []
    robot_edges = list(graph.out_edges(robot, keys=True))
    for _, x, label in robot_edges:
        twice = sum(1 for e in robot_edges if e[1] == x) > 1
        action = f"ACTION({x}:{label})" if twice else f"ACTION({x})"
        states.append({"name": action, "kind": "action", "object": None, "target": x,
                       "label": label, "constraint": constraint(label, x)})
        trans += [{"trigger": "intend", "source": "FREE_MOTION", "dest": action, "target": x, "label": label},
                  {"trigger": "grasp", "source": action, "dest": f"FREE_MOTION({x})"},
                  {"trigger": "leave", "source": action, "dest": "FREE_MOTION"}]
        if x not in held:
            held.append(x)
    for x in held:
        states.append({"name": f"FREE_MOTION({x})", "kind": "holding", "object": x, "target": None,
                       "label": None, "constraint": None})
        trans.append({"trigger": "release", "source": f"FREE_MOTION({x})", "dest": "FREE_MOTION"})
        out = list(graph.out_edges(x, keys=True))
        for _, y, label in out:
            twice = sum(1 for e in out if e[1] == y) > 1
            name = f"INTERACTION({x}, {y}:{label})" if twice else f"INTERACTION({x}, {y})"
            states.append({"name": name, "kind": "interaction", "object": x, "target": y,
                           "label": label, "constraint": constraint(label, y)})
            trans += [{"trigger": "intend", "source": f"FREE_MOTION({x})", "dest": name, "target": y, "label": label},
                      {"trigger": "done", "source": name, "dest": f"FREE_MOTION({x})"}]
    return {"format": 1, "scene": graph.graph.get("scene"), "robot": robot, "initial": "FREE_MOTION",
            "auto_transitions": False, "states": states, "transitions": trans}


def kitchen() -> nx.MultiDiGraph:
    """The paper's kitchen: baxter grasps lid and scoop; lid covers the pot, scoop fills it."""
    return make_graph("baxter", ["grasp"], [
        {"name": "pot", "slots": ["cover", "fill"]},
        {"name": "lid", "actions": ["cover"], "slots": ["grasp"]},
        {"name": "scoop", "actions": ["fill"], "slots": ["grasp"]},
    ], scene="kitchen")


def kitchen_spec() -> dict:
    return make_spec(kitchen(), {"fill": [0.12, 0.12, 0.08]})


def lock_scene() -> nx.MultiDiGraph:
    """The kitchen plus a key that opens a stateful lock and a drawer the robot pulls or pushes."""
    return make_graph("baxter", ["grasp", "pull", "push"], [
        {"name": "pot", "slots": ["cover", "fill"]},
        {"name": "lid", "actions": ["cover"], "slots": ["grasp"]},
        {"name": "scoop", "actions": ["fill"], "slots": ["grasp"]},
        {"name": "key", "actions": ["unlock", "lock"], "slots": ["grasp"]},
        {"name": "lock", "states": {"closed": ((), ["unlock"]), "open": ((), ["lock"])}},
        {"name": "drawer", "states": {"closed": ((), ["pull"]), "open": ((), ["push"]), "half": ((), ["pull", "push"])}},
    ], scene="lockkey")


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
    return make_spec(make_graph("baxter", ["grasp"], objects, scene="thirty"), {"fill": [0.1, 0.1, 0.05]})
