"""Intention classification: which object is the operator's hand heading for?

features (eq. 5 and history), velocity (filter and onset), onset (cut trials), operator
(the simulated operators), layouts and dataset (simulated and stored trials),
trial_import (other layouts -> the dataset format), models (paper, mincost, default),
trigger (FSM filter, threshold with hysteresis), evaluate and paired (metrics and paired
comparisons), plots, and classifier_source (the run-time IntentSource `ClassifierIntent`,
exported here lazily so that `import afford.intent` stays light). The studies that trained
and judged the shipped model are in the repository's studies/, not in the package.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from afford.intent.classifier_source import ClassifierIntent

__all__ = ["ClassifierIntent"]


def __getattr__(name: str) -> Any:
    if name == "ClassifierIntent":
        from afford.intent.classifier_source import ClassifierIntent

        return ClassifierIntent
    raise AttributeError(f"module 'afford.intent' has no attribute {name!r}")
