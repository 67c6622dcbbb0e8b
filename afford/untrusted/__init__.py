"""Reading files afford did not write: bounded in size, depth and number size."""

from afford.untrusted.bounded_json import (
    MAX_DEPTH,
    MAX_INT_DIGITS,
    parse_json,
    read_bounded,
    read_json,
    read_text,
)
from afford.untrusted.describe import describe
from afford.untrusted.file_failure import cannot_read, cannot_write
from afford.untrusted.same_file import refuse_input_as_output
from afford.untrusted.shown_name import shown, terminal_safe

__all__ = ["MAX_DEPTH", "MAX_INT_DIGITS", "cannot_read", "cannot_write", "describe", "parse_json", "read_bounded",
           "read_json", "read_text", "refuse_input_as_output", "shown", "terminal_safe"]
