# The README's quick start: `make demo` and `make test` (the default suite, a few minutes);
# `make test-slow` runs the slow tests (browser, ROS, the wheel, long stress runs, studies).
# Each creates .venv on first use.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
STAMP_TEST := $(VENV)/.installed-test
STAMP_BENCH := $(VENV)/.installed-bench
export MPLBACKEND := Agg
SHELL := /bin/bash

.PHONY: demo test test-slow lint quick debian-packages ros-apt generated check-generated bench clean

$(BIN)/python:
	@echo "== creating $(VENV) (a Python virtual environment for afford)"
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

# pip's own progress is hidden (-q); these lines say what is happening and for how long
$(STAMP): $(BIN)/python pyproject.toml
	@echo "== installing afford and its dependencies into $(VENV): numpy, networkx, transitions, lark,"
	@echo "   CasADi, pinocchio with Baxter's model, scikit-learn, scipy, matplotlib, pygraphviz (with Graphviz)"
	@echo "   (about 2 minutes the first time)"
	@SECONDS=0; $(BIN)/pip install -q -e . && echo "   installed in $${SECONDS} s"
	@touch $@

$(STAMP_TEST): $(BIN)/python pyproject.toml
	@echo "== installing afford with its test tools into $(VENV): pytest, hypothesis, jsonschema, mypy, ruff"
	@echo "   (about 2 minutes the first time)"
	@SECONDS=0; $(BIN)/pip install -q -e '.[test]' && echo "   installed in $${SECONDS} s"
	@touch $@ $(STAMP)

$(STAMP_BENCH): $(BIN)/python pyproject.toml
	@echo "== installing the bench extra into $(VENV): pink and daqp, to compare the IK step with"
	$(BIN)/pip install -q -e '.[bench]'
	@touch $@ $(STAMP)

demo: $(STAMP)
	$(BIN)/afford demo

# Debian's chromium (the viewer's browser tests, slow), where apt-get is available and we are
# root (CI); elsewhere the tests that need it skip and say why. Graphviz comes with pygraphviz.
define apt_install
if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
  if ! { $(1); }; then \
    { apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
      --no-install-recommends $(2); } \
    || echo "apt-get could not install $(2): their tests will skip"; \
  fi; \
fi
endef

debian-packages:
	@$(call apt_install,command -v chromium >/dev/null 2>&1,chromium fonts-dejavu-core)

# the default suite: everything not marked slow (pyproject.toml's markers)
test: $(STAMP_TEST) lint
	$(BIN)/python -m pytest -q -p no:cacheprovider -m "not slow"

# the slow tests: the browser, ROS, the wheel, the long stress runs and the studies
test-slow: $(STAMP_TEST) debian-packages ros-apt
	$(BIN)/python -m pytest -q -p no:cacheprovider -m slow
	$(BIN)/python -m pytest -q -p no:cacheprovider studies/tests

# The live tests' ROS side: ../shared/ros installs ROS 1 itself on first use; rosbridge also
# needs the package.xml of std_msgs, sensor_msgs and trajectory_msgs to load their types, which
# Debian ships in the -dev packages, and the fake Panda node trajectory_msgs' Python module.
# Installed only as root with apt-get and ../shared beside (as in CI).
ROS_APT := libstd-msgs-dev libsensor-msgs-dev libtrajectory-msgs-dev python3-trajectory-msgs
ros-apt:
	@if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null && [ -d ../shared/ros ] \
	    && ! { [ -f /usr/share/sensor_msgs/package.xml ] && [ -f /usr/share/trajectory_msgs/package.xml ] \
	           && /usr/bin/python3 -c "import trajectory_msgs.msg" 2>/dev/null; }; then \
	  apt-get update -q >/dev/null 2>&1 || true; \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $(ROS_APT) >/dev/null; \
	fi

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

# studies/ (operator styles, oracles, sweeps, the recording generator): not shipped, and
# their tests run apart from `make test` (the style oracle's take over a minute)
.PHONY: studies
studies: $(STAMP_TEST)
	$(BIN)/python -m pytest -q -p no:cacheprovider studies/tests

# the bench extra brings pink (and a QP solver for it) to measure the IK step against
bench: $(STAMP_BENCH)
	$(BIN)/afford bench

clean:
	rm -rf $(VENV) build dist *.egg-info .mypy_cache .ruff_cache
