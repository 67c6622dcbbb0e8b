# The README's quick start: `make demo` and `make test`. Each creates .venv on first use.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
STAMP_TEST := $(VENV)/.installed-test
STAMP_BENCH := $(VENV)/.installed-bench
export MPLBACKEND := Agg

.PHONY: demo test quick debian-packages generated check-generated bench clean

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml setup.py
	$(BIN)/pip install -q -e .
	@touch $@

$(STAMP_TEST): $(BIN)/python pyproject.toml setup.py
	$(BIN)/pip install -q -e '.[test]'
	@touch $@ $(STAMP)

$(STAMP_BENCH): $(BIN)/python pyproject.toml setup.py
	$(BIN)/pip install -q -e '.[bench]'
	@touch $@ $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m afford.demo

# Debian's chromium (the viewer's browser tests) and graphviz (graph layout), where apt-get
# is available and we are root (CI); elsewhere the tests that need them skip and say why.
debian-packages:
	@if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
	  if ! command -v chromium >/dev/null 2>&1 || ! command -v dot >/dev/null 2>&1; then \
	    { apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
	      --no-install-recommends chromium graphviz fonts-dejavu-core; } \
	    || echo "apt-get could not install chromium/graphviz: their tests will skip"; \
	  fi; \
	fi

test: $(STAMP_TEST) debian-packages
	$(BIN)/python -m pytest -q -p no:cacheprovider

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
	rm -rf $(VENV) build dist *.egg-info
