# fishrl: `make help` lists the targets. Every target builds the virtual environment it needs.
PY      ?= python3.11
VENV    ?= .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.PHONY: help venv demo test lint format bench clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-8s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	# torch 2.13.0 is the CPU build on local disk; anything else downloads a multi-GB CUDA build.
	$(BIN)/pip install -q torch==2.13.0
	$(BIN)/pip install -q -e '.[dev,sweeps]'
	touch $(STAMP)

venv: $(STAMP)  ## build the virtual environment (.venv)

demo: $(STAMP)  ## the main job on a small default: simulate a 25 V step, write CSV + PNG
	$(BIN)/fishrl-simulate out=outputs/demo/trajectory.csv

test: $(STAMP)  ## lint and run the whole test suite
	$(BIN)/ruff check fishrl tests benchmarks
	$(BIN)/python -m pytest -q

lint: $(STAMP)  ## ruff lint
	$(BIN)/ruff check fishrl tests benchmarks

format: $(STAMP)  ## ruff format + autofix
	$(BIN)/ruff format fishrl tests benchmarks
	$(BIN)/ruff check --fix fishrl tests benchmarks

bench: $(STAMP)  ## physics throughput table (docs/performance.md)
	$(BIN)/python benchmarks/physics.py

clean:  ## remove the venv and outputs
	rm -rf $(VENV) outputs multirun
