"""`afford bench`: one section per stage, each a module with `run(quick, progress) -> dict`.

The sections' dicts are merged into the one JSON object that INTERFACES.md describes.
"""

# section name -> module; each module has run(quick: bool, progress) -> dict and table(result) -> str
SECTIONS = {
    "compile": "afford.bench.compile",
    "runtime": "afford.bench.runtime",
    "ik": "afford.bench.ik",
}
