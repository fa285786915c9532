# RoboBK: two commands matter.
#   make demo   set everything up and run the main job
#   make test   set everything up and run every test
SHELL := /bin/bash
VENV  := .venv
BIN   := $(VENV)/bin
STAMP := $(VENV)/.robobk-installed
# test workers: twice the cores of the 2-core machines the suite is sized for, because much of
# it waits on simulators (simavr in lockstep, Drake's renderer, Chromium), not on a core
JOBS  ?= 4

.PHONY: setup demo test bench verify firmware lock clean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt scripts/setup.sh scripts/system-packages.txt
	bash scripts/setup.sh
	touch $@

demo: setup
	$(BIN)/robobk check models/feeding.net.yaml
	$(BIN)/robobk verify models/feeding.net.yaml --out runs/verify-feeding
	$(BIN)/robobk simulate --bites 3

test: setup
	$(BIN)/python -m pytest -n $(JOBS) --dist loadgroup -q --doctest-modules petri robobk verification benchmarks fuzz tests

bench: setup
	$(BIN)/python -m pip install -q -c constraints.txt -e '.[test,parts,bench]'
	$(BIN)/python -m benchmarks

verify: setup
	$(BIN)/robobk verify models/feeding.net.yaml --cross-check spin --out runs/verify-feeding
	$(BIN)/robobk verify models/feeding.net.yaml --compose models/plant.net.yaml \
	    --compose models/faults.net.yaml --properties models/composed.properties.yaml \
	    --portions 1000 --cross-check spin --out runs/verify-composed
	$(BIN)/robobk verify-model --out runs/verify-model
	$(BIN)/robobk verify-model --printed --out runs/verify-model-printed

firmware:
	$(MAKE) -C firmware

# refresh constraints.txt (the pinned versions every install uses) from what resolves today
lock: setup
	$(BIN)/python -m pip install -q --upgrade -e '.[test,parts,bench]'
	{ echo "# Pinned versions of every Python package RoboBK installs (with the test and bench"; \
	  echo "# extras): scripts/setup.sh and make bench install with -c constraints.txt."; \
	  echo "# Refresh with make lock after changing a dependency in pyproject.toml."; \
	  $(BIN)/python -m pip freeze --exclude-editable; } > constraints.txt
	touch $(STAMP)

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info
	-$(MAKE) -C firmware clean
