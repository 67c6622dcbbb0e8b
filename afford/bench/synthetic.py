"""Synthetic scenes of any size, for the compile benchmark and the tests."""

from __future__ import annotations

import random

import yaml

from afford.robots import DEFAULT_ROBOT

LABELS = ("cover", "fill", "unlock", "lock", "pour", "wipe", "place", "stack", "push", "hang")


def synthetic_scene(n_objects: int, seed: int = 0, actions_per_object: int = 2) -> str:
    """YAML text of a kitchen-like scene: every object graspable, a few actions each.

    Edges grow linearly with the object count (each label is accepted by a bounded number
    of objects, about 4 / 10 × 10 label kinds), like real scenes where an object affords a
    handful of actions.
    """
    rng = random.Random(seed)
    variants = max(7, n_objects // 4)  # each label variant is accepted by about 4 objects
    objects = []
    for i in range(n_objects):
        own_slots = rng.sample(LABELS, 1)
        slots: list = [{"name": "grasp", "approach": {"point": [0, 0, round(rng.uniform(0, 0.05), 3)], "radius": 0.1, "depth": 0.4}}]
        for label in own_slots:
            slots.append({"name": f"{label}{i % variants}", "region": {"center": [0, 0, 0.1], "size": [0.1, 0.1, 0.05]}})
        obj = {
            "name": f"obj{i}",
            "pose": {"position": [round(rng.uniform(0.5, 0.9), 3), round(rng.uniform(-0.4, 0.4), 3), -0.05],
                     "rpy": [0, 0, round(rng.uniform(-3.1, 3.1), 3)]},
            "actions": [f"{rng.choice(LABELS)}{rng.randrange(variants)}" for _ in range(actions_per_object)],
            "slots": slots,
        }
        if i % 10 == 9:  # every tenth object is stateful
            obj["initial"] = "closed"
            obj["states"] = {"closed": {"slots": ["unlock"]}, "open": {"slots": ["lock"]}}
        objects.append(obj)
    if n_objects:
        objects[0]["actions"] = list(objects[0]["actions"]) + ["unlock", "lock"]
    doc = {"afford": 1, "scene": f"synthetic{n_objects}", "robot": {"name": DEFAULT_ROBOT, "actions": ["grasp"]}, "objects": objects}
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None)
