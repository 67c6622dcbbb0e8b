# The README's quick start: `make demo` and `make test`. Each creates .venv on first use.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
STAMP_TEST := $(VENV)/.installed-test
STAMP_BENCH := $(VENV)/.installed-bench
export MPLBACKEND := Agg

.PHONY: demo test lint quick generated check-generated bench clean

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/pip install -q -e .
	@touch $@

$(STAMP_TEST): $(BIN)/python pyproject.toml
	$(BIN)/pip install -q -e '.[test]'
	@touch $@ $(STAMP)

$(STAMP_BENCH): $(BIN)/python pyproject.toml
	$(BIN)/pip install -q -e '.[bench]'
	@touch $@ $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m afford.demo

test: $(STAMP_TEST) lint
	$(BIN)/python -m pytest -q -p no:cacheprovider

# ruff and mypy as configured in pyproject.toml (mypy: strict on scene, compiler, spec, runtime,
# constraints, ik; ordinary elsewhere)
lint: $(STAMP_TEST)
	$(BIN)/ruff check .
	$(BIN)/mypy

quick: $(STAMP_TEST)
	$(BIN)/python -m pytest -q -x -m "not slow" -p no:cacheprovider

generated: $(STAMP)
	for s in scenes/*.yaml scenes/*.afford; do [ -f "$$s" ] && $(BIN)/afford compile "$$s" || exit 1; done

check-generated: $(STAMP)
	for s in scenes/*.yaml scenes/*.afford; do [ -f "$$s" ] && $(BIN)/afford compile --check "$$s" || exit 1; done

# the bench extra brings pink (and a QP solver for it) to measure the IK step against
bench: $(STAMP_BENCH)
	$(BIN)/afford bench

clean:
	rm -rf $(VENV) build dist *.egg-info .mypy_cache .ruff_cache
