"""The run time: the supervisor's machine, its events, intention sources, and the tick."""

from afford.runtime.events import Event, Tolerances
from afford.runtime.geometric_intent import GeometricIntent, IntentSource
from afford.runtime.load import load_spec
from afford.runtime.result import StepResult
from afford.runtime.supervisor import Supervisor

__all__ = ["Event", "GeometricIntent", "IntentSource", "StepResult", "Supervisor",
           "Tolerances", "load_spec"]
