"""The DSL grammar (`afford.lark`), shipped as the package `afford.grammar` (see setup.py)."""
