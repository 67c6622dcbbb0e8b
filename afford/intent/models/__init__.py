"""The intention classifiers behind one interface (base.IntentModel), and their files.

A model is named by a file, or by a word: `default` (the shipped model) or a training-free
kind (`mincost`, with its default β), so those need no training run. A model file is JSON:
{"kind": "paper" | "mincost" | "default" | "learned", "format": 1, "filter": {...},
...the model's arrays}. Loading validates every field and raises DataError on a bad file.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

from afford.errors import DataError
from afford.intent.models.default import DefaultModel
from afford.intent.models.learned import LearnedModel
from afford.intent.models.mincost import MinCost
from afford.intent.models.model_base import (
    FORMAT,
    IntentModel,
    Predictor,
    bad_model,
    filter_from_dict,
)
from afford.intent.models.paper import PaperModel
from afford.untrusted import read_json

KINDS: dict[str, type[IntentModel]] = {"paper": PaperModel, "mincost": MinCost, "default": DefaultModel,
                                       "learned": LearnedModel}
MAX_MODEL_BYTES = 64 << 20
SHIPPED = "intent_default.json"  # in afford/data: the shipped default model
TRAINING_FREE = ("mincost",)  # kinds usable untrained: `load_model("mincost")`

__all__ = ["KINDS", "TRAINING_FREE", "IntentModel", "Predictor", "load_model", "make_model", "model_from_dict",
           "save_model", "shipped_model"]


def make_model(kind: str) -> IntentModel:
    """An untrained model of this kind."""
    if kind not in KINDS:
        raise DataError(f"unknown model kind {kind!r} (expected one of {', '.join(KINDS)})")
    return KINDS[kind]()


def model_from_dict(d, path: str = "<model>") -> IntentModel:
    if not isinstance(d, dict):
        raise bad_model(path, "a model file must be a JSON object")
    kind, fmt = d.get("kind"), d.get("format")
    if kind not in KINDS:
        raise bad_model(path, f"unknown kind {kind!r}")
    if fmt != FORMAT:
        raise bad_model(path, f"format {fmt!r} is not {FORMAT}")
    try:
        return KINDS[kind]._from_params(d, filter_from_dict(d.get("filter", {})))
    except (KeyError, ValueError, TypeError, IndexError, OverflowError) as e:
        msg = f"missing field {e}" if isinstance(e, KeyError) else str(e)
        raise bad_model(path, msg[:300]) from None
    except (RecursionError, MemoryError):
        raise bad_model(path, "its arrays are nested too deep or too large") from None


def load_model(path: str | Path) -> IntentModel:
    """Read a model file, or name one: `default` (the shipped model) or a training-free kind
    (`mincost`); DataError if the file is bad."""
    if str(path) == "default":
        return shipped_model()
    if str(path) in TRAINING_FREE and not Path(path).exists():
        return make_model(str(path))
    if str(path) == "paper" and not Path(path).exists():
        raise DataError("the paper model has no training-free form: train one with "
                        "`afford intent train DATA --model paper -o paper.json` and name that file")
    p = Path(path)
    data = read_json(p, MAX_MODEL_BYTES)  # bounded: size read, nesting, no NaN, no huge integers
    return model_from_dict(data, str(p))


def save_model(model: IntentModel, path: str | Path) -> None:
    Path(path).write_text(json.dumps(model.to_dict(), separators=(",", ":")) + "\n", encoding="utf-8")


def shipped_model() -> IntentModel:
    """The default model shipped in afford/data (trained once on simulated layouts)."""
    text = resources.files("afford.data").joinpath(SHIPPED).read_text(encoding="utf-8")
    return model_from_dict(json.loads(text), f"afford/data/{SHIPPED}")
