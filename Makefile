# Two commands do all set-up on a fresh machine:
#   make demo   creates .venv/, installs lmpsed and its dependencies, builds the plugin, runs the default case
#               (a grain under water on a load cell, cases/demo/buoyancy_2d.toml) and draws it (runs/demo/plots/)
#   make test   the same set-up, then the default test suite
VENV   ?= .venv
PY     := $(VENV)/bin/python
PYTHON ?= python3
# test workers (pytest-xdist): one per core; each test file stays on one worker (its module fixtures run once)
JOBS   ?= auto

.PHONY: setup demo test test-all liggghts clean

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	touch $@

# LIGGGHTS (second, independent DEM engine) from Debian; needs root or sudo.
liggghts:
	@command -v liggghts >/dev/null 2>&1 || { \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q liggghts; }

setup: $(VENV)/.installed liggghts
	$(VENV)/bin/lmpsed build-plugin

demo: setup
	$(VENV)/bin/lmpsed run cases/demo/buoyancy_2d.toml --out runs/demo
	$(VENV)/bin/lmpsed plot runs/demo --color pressure

test: setup
	$(PY) -m pytest -q -n $(JOBS) --dist loadfile

test-all: setup
	$(PY) -m pytest -q -m '' -n $(JOBS) --dist loadfile

clean:
	rm -rf runs build *.egg-info
