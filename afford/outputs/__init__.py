"""Writing results: whole folders swapped in at once, single files replaced atomically.

Every path here comes from the user, so each failure is an InputError naming the path and
what would work (the CLI exits 2), and nothing is ever left half-written.
"""

from afford.outputs.file_write import write_output_file
from afford.outputs.folder_swap import replace_folder
from afford.outputs.path_checks import refuse_empty, refuse_inputs

__all__ = ["refuse_empty", "refuse_inputs", "replace_folder", "write_output_file"]
