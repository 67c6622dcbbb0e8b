"""Bounds on untrusted scene files, so a hostile file costs little to reject."""

MAX_FILE_BYTES = 1 << 20  # 1 MiB: a scene of thousands of objects fits well inside
MAX_DEPTH = 32  # the format nests 6 deep; anything far deeper is not a scene
MAX_NODES = 1_000_000  # values in a file, aliases expanded (1 MiB holds at most ~500k)
MAX_ALIAS_NODES = 100_000  # extra values that aliases may add: stops "billion laughs" files
MAX_NAME_LENGTH = 64
# What a scene may expand into. Each object acting on every other gives edges in objects²,
# and every edge gives at most one supervisor state (so states <= 2 x edges + 1, transitions
# <= 3 x edges) and about 2 KB of artefacts; the 2000-object benchmark scene has ~4600 edges.
# Raise it with `--max-edges N` (afford compile, check, viz) or the max_edges argument.
MAX_EDGES = 10_000
# The actions and slots of all graph nodes together (a state repeats its object's shared
# ones, so states x labels): at most this many per allowed edge, so --max-edges raises both.
LABELS_PER_EDGE = 20
