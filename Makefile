# pafl: every target installs what it needs into .venv on a fresh machine.
PY        ?= python3
VENV      := .venv
BIN       := $(VENV)/bin
STAMP     := $(VENV)/.installed
PROFILE   ?= full
# Hydra launcher of the sweeps (ablation, train-table1): basic (one job after another), joblib, submitit_local, slurm
LAUNCHER  ?= basic
export WANDB_MODE ?= offline

.PHONY: install test test-trust test-all demo train train-table1 table1 train-racing-mw student student-racing-mw latency bench ablation lint clean

$(STAMP): pyproject.toml requirements.lock plugins/pafl-example-plugin/pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q torch==2.13.0
	$(BIN)/pip install -q -r requirements.lock
	$(BIN)/pip install -q --no-deps -e . -e plugins/pafl-example-plugin
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q

# Trust: hostile and damaged checkpoints, kill during a save, SIGINT/SIGTERM, bad input, the Gymnasium view
# (also part of `make test`; docs/trust.md).
test-trust: $(STAMP)
	$(BIN)/python -m pytest -q tests/trust tests/env/test_gym_env.py

test-all: $(STAMP)
	$(BIN)/python -m pytest -q -m ""

# The main job: evaluate the shipped Columns teacher, write the table and plots.
demo: $(STAMP)
	$(BIN)/pafl-eval assets/columns_teacher --out runs/demo --no-wandb

# Reproduce the shipped showcase teacher (Columns case 0 only, planner's drone).
train: $(STAMP)
	$(BIN)/pafl-train experiment=columns_case0_teacher

# Table I from the shipped checkpoints (assets/table1.yaml): every case of every world, 20 runs each.
table1: $(STAMP)
	$(BIN)/pafl-table1 --out runs/table1

# Retrain every Table I teacher (PA and k_pa = 0 per world, one Hydra sweep on LAUNCHER: hours), then the table.
train-table1: $(STAMP)
	$(BIN)/pafl-table1 --train --launcher $(LAUNCHER) --out runs/table1_retrained

train-racing-mw: $(STAMP)
	$(BIN)/pafl-train experiment=racing_mw_teacher

# The vision student on Columns: teacher checkpoint -> frames -> autoencoder -> DAgger -> evaluation.
student: $(STAMP)
	$(BIN)/pafl-vision experiment=columns_student

student-racing-mw: $(STAMP)
	$(BIN)/pafl-vision experiment=racing_mw_student

latency: $(STAMP)
	$(BIN)/pafl-latency $(or $(RUN),$(lastword $(sort $(wildcard runs/columns_student/*))))

bench: $(STAMP)
	$(BIN)/pafl-bench

# PA teacher vs k_pa = 0 teacher on Racing MW, one Hydra multirun, then a comparison table.
# PROFILE=smoke shrinks the budget to minutes; LAUNCHER=joblib trains the two teachers side by side.
ablation: $(STAMP)
	$(BIN)/pafl-ablation --profile $(PROFILE) --launcher $(LAUNCHER)

lint: $(STAMP)
	$(BIN)/ruff check pafl tests plugins

clean:
	rm -rf runs .pytest_cache
