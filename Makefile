# The README's quick start: `make demo` and `make test`. Each creates .venv on first use.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
STAMP_TEST := $(VENV)/.installed-test
STAMP_BENCH := $(VENV)/.installed-bench
export MPLBACKEND := Agg

.PHONY: demo test quick generated check-generated bench clean ros-apt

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

test: $(STAMP_TEST) ros-apt
	$(BIN)/python -m pytest -q -p no:cacheprovider

# The live tests' ROS side: ../shared/ros installs ROS 1 itself on first use; rosbridge also
# needs the package.xml of std_msgs and sensor_msgs to load their types, which Debian ships in
# the -dev packages. Installed only as root with apt-get and ../shared beside (as in CI).
ROS_APT := libstd-msgs-dev libsensor-msgs-dev
ros-apt:
	@if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null && [ -d ../shared/ros ] \
	    && ! [ -f /usr/share/sensor_msgs/package.xml ]; then \
	  apt-get update -q >/dev/null 2>&1 || true; \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $(ROS_APT) >/dev/null; \
	fi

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
