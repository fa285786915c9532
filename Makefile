# RoboBK: two commands matter.
#   make demo   set everything up and run the main job
#   make test   set everything up and run every test
SHELL := /bin/bash
VENV  := .venv
BIN   := $(VENV)/bin
STAMP := $(VENV)/.robobk-installed
JOBS  ?= 2

.PHONY: setup demo test bench firmware clean

setup: $(STAMP)

$(STAMP): pyproject.toml scripts/setup.sh scripts/system-packages.txt
	bash scripts/setup.sh
	touch $@

demo: setup
	$(BIN)/robobk check models/feeding.net.yaml
	$(BIN)/robobk simulate --bites 3

test: setup
	$(BIN)/python -m pytest -n $(JOBS) -q --doctest-modules petri tests

bench: setup
	$(BIN)/python -m verification.bench

firmware:
	$(MAKE) -C firmware

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info
	-$(MAKE) -C firmware clean
