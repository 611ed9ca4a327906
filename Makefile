# The two README commands: `make demo` and `make test`. Each builds .venv/ when it is
# missing or stale (requirements.txt or a package's setup files changed).
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
PKGS   := ros2_ws/src/origami_msgs_py ros2_ws/src/origami_sim ros2_ws/src/vicon_replay ros2_ws/src/origami_twin
PKG_FILES := $(foreach p,$(PKGS),$(p)/setup.py $(p)/setup.cfg $(p)/package.xml)

.PHONY: venv demo test lint colcon clean

venv: $(STAMP)

$(STAMP): requirements.txt $(PKG_FILES)
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps $(foreach p,$(PKGS),-e $(p))
	@touch $(STAMP)

demo: $(STAMP)
	$(PY) -m origami_sim.dynamics
	$(PY) -m origami_twin.demo --out out --force

test: $(STAMP)
	@# Compile (or load from numba's cache) every engine kernel once, before tests fan out.
	$(PY) -m origami_sim.dynamics
	@# Two workers, each taking whole test files (their module fixtures run once): the CI
	@# machine's two cores. One file alone: .venv/bin/python -m pytest tests/test_x.py
	$(PY) -m pytest -n 2 --dist loadfile tests

lint: $(STAMP)
	$(VENV)/bin/ruff check .

colcon: $(STAMP)
	cd ros2_ws && ../$(VENV)/bin/colcon build --symlink-install

clean:
	rm -rf $(VENV) out ros2_ws/build ros2_ws/install ros2_ws/log
