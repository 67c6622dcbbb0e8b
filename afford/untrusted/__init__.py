"""Reading files afford did not write: bounded in size, depth and number size."""

from afford.untrusted.bounded_json import (
    MAX_DEPTH,
    MAX_INT_DIGITS,
    parse_json,
    read_bounded,
    read_json,
)
from afford.untrusted.describe import describe
from afford.untrusted.same_file import refuse_input_as_output

__all__ = ["MAX_DEPTH", "MAX_INT_DIGITS", "describe", "parse_json", "read_bounded", "read_json", "refuse_input_as_output"]
