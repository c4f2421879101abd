# fishrl: `make help` lists the targets. Every target builds the virtual environment it needs.
PY      ?= python3.11
VENV    ?= .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
# mutants tested at a time (make mutants JOBS=8 on a bigger machine)
JOBS    ?= 2
DEMO_POLICY ?= docs/runs/agent/agent_commanded_distilled_seed0/checkpoints/policy_best.pt

.PHONY: help venv demo test test-fast lint format docs bench figures agent-figures camera-figures grid-figures reproduce reproduce-smoke mutants clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-8s %s\n", $$1, $$2}'

# pip byte-compiles the installed files one at a time (~1 min here); compileall does it on every
# core instead. They must be compiled at install: this host sets PYTHONDONTWRITEBYTECODE=1, so a
# module left uncompiled is compiled from source by every process that imports it (docs/testing.md).
# Not compiled: the packages' own test folders (never imported here; 18 % of the files; matched
# below site-packages/, so a clone under a tests/ folder still compiles) and torch's
# Python 3.12-only test helper (pip skips it too).
$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --no-compile --upgrade pip
	# torch 2.13.0 is the CPU build on local disk; anything else downloads a multi-GB CUDA build.
	$(BIN)/pip install -q --no-compile torch==2.13.0
	# setuptools warns about every editable install (a note, not a fault of this project): silenced
	PYTHONWARNINGS=ignore $(BIN)/pip install -q --no-compile -e '.[dev,docs,sweeps,tracking,ray,optuna]'
	$(BIN)/python -m compileall -q -j 0 -x 'site-packages/(.*/)?tests?/|py312_intrinsics' $(VENV)/lib > /dev/null
	touch $(STAMP)

venv: $(STAMP)  ## build the virtual environment (.venv)

demo: $(STAMP)  ## the main job on small defaults: simulate, train (debug), Figs 7-9 of a shipped policy vs the baseline
	$(BIN)/fishrl-simulate out=outputs/demo/trajectory.csv
	$(BIN)/fishrl-train experiment=debug hydra.run.dir=outputs/train/debug
	rm -rf outputs/demo/eval
	$(BIN)/fishrl-eval -m policy=$(DEMO_POLICY),baseline eval=yaw_grid,yaw_manoeuvre hydra.sweep.dir=outputs/demo/eval
	$(BIN)/fishrl-figures "results=[$$(find outputs/demo/eval -name eval_meta.json -exec dirname {} \; | sort | paste -sd, -)]" \
	  out=outputs/demo/figures
	@echo "Figs 7-9 and paper_comparison.md of $(DEMO_POLICY) beside the baseline: outputs/demo/figures/"

# mypy (~57 s cold, one core) runs beside pytest, which leaves a core idle at times (subprocess
# start-ups, waits, the last test: ~10 s saved on a clean clone here); make test fails if either fails
test: $(STAMP)  ## lint, type-check fishrl/ and run the whole test suite, one pytest-xdist worker per core (docs/testing.md)
	$(BIN)/ruff check fishrl tests benchmarks tools
	$(BIN)/mypy > .mypy.log 2>&1 & mypy=$$!; \
	  $(BIN)/python -m pytest -q -n auto --dist worksteal --durations=15; tests=$$?; \
	  wait $$mypy; types=$$?; cat .mypy.log; exit $$(( tests || types ))

test-fast: $(STAMP)  ## the fast layer: every test not marked slow (under a minute here; docs/testing.md)
	$(BIN)/python -m pytest -q -m "not slow" -n auto --dist worksteal --durations=5

lint: $(STAMP)  ## ruff lint and mypy
	$(BIN)/ruff check fishrl tests benchmarks tools
	$(BIN)/mypy

format: $(STAMP)  ## ruff format + autofix
	$(BIN)/ruff format fishrl tests benchmarks tools
	$(BIN)/ruff check --fix fishrl tests benchmarks tools

docs: $(STAMP)  ## the site: regenerate the reference and zoo pages, then mkdocs build --strict into site/
	$(BIN)/python tools/config_reference.py && $(BIN)/python tools/docs_pages.py
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict

bench: $(STAMP)  ## one report, fishrl beside MuJoCo, SB3 and TorchRL's DDPG on this machine (~5 min; outputs/bench/bench.csv)
	$(BIN)/python benchmarks/report.py

figures: $(STAMP)  ## Figs 7-10, paper_comparison.md and tables/ from the runs in docs/runs beside the baseline
	. $(BIN)/activate && bash sweeps/figures.sh docs/figures

agent-figures: $(STAMP)  ## docs/figures/agent/ from every run in docs/runs/agent (the one agent; ~10 min)
	. $(BIN)/activate && RECOMMENDED=agent_commanded_distilled bash sweeps/figures.sh docs/figures/agent docs/runs/agent

camera-figures: $(STAMP)  ## docs/figures/camera/ from the image-only agents in docs/runs/camera (~8 min)
	. $(BIN)/activate && bash sweeps/figures.sh docs/figures/camera docs/runs/camera

grid-figures: $(STAMP)  ## docs/figures/grid/ from the shipped policies of the readings grid (~3 min)
	. $(BIN)/activate && bash sweeps/figures.sh docs/figures/grid docs/runs/grid yaw_grid,yaw_manoeuvre

reproduce: $(STAMP)  ## the readings x termination grid over 5 seeds and the pixel preset over 3, evaluated and drawn (~4 h 25 min here)
	. $(BIN)/activate && bash sweeps/reproduce.sh full multirun/reproduce_full

reproduce-smoke: $(STAMP)  ## the same pipeline on debug settings, 2 configurations x 2 seeds and one pixel job (~2 min)
	. $(BIN)/activate && bash sweeps/reproduce.sh smoke multirun/reproduce_smoke

mutants: $(STAMP)  ## mutation testing of physics, reward, tasks, env core, resume, evaluate (hours; docs/testing.md)
	$(BIN)/python tools/mutants.py $(MODULES) --jobs $(JOBS)

clean:  ## remove the venv and outputs
	rm -rf $(VENV) outputs multirun
