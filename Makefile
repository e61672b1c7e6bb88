# pafl: every target installs what it needs into .venv on a fresh machine.
PY        ?= python3
VENV      := .venv
BIN       := $(VENV)/bin
STAMP     := $(VENV)/.installed
PROFILE   ?= full
# Hydra launcher of the sweeps (ablation, ablation-train, camera-study): basic (one job after another), joblib, submitit_local, slurm
LAUNCHER  ?= basic
export WANDB_MODE ?= offline
# pytest workers of the test targets (pytest-xdist; one torch thread each, tests/conftest.py): one per core here
TEST_WORKERS ?= 2

.PHONY: install test test-trust test-all demo train results manifests train-table1 table1 train-racing-mw student student-racing-mw latency bench generalise ablation ablation-train camera-study lint clean

# torch's wheel is unpacked without pip's serial byte-compiling (about 30 s here) and its files (and its dependencies')
# compiled in the background while the rest downloads: with PYTHONDONTWRITEBYTECODE set, as on this machine, no .pyc
# would be written later. compileall's errors are ignored as pip's are (torch ships a py312-only test file).
$(STAMP): pyproject.toml requirements.lock plugins/pafl-example-plugin/pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q --no-compile torch==2.13.0
	$(BIN)/python -m compileall -q $$(ls -d $$($(BIN)/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/*) \
	  > $(VENV)/compileall.log 2>&1 & $(BIN)/pip install -q -r requirements.lock; status=$$?; wait; exit $$status
	$(BIN)/pip install -q --no-deps -e . -e plugins/pafl-example-plugin
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadgroup

# Trust: hostile and damaged checkpoints, kill during a save, SIGINT/SIGTERM, bad input, the Gymnasium view
# (also part of `make test`; docs/trust.md).
test-trust: $(STAMP)
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadgroup tests/trust tests/env/test_gym_env.py

test-all: $(STAMP)
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadgroup -m ""

# The main job: evaluate the shipped Columns teacher, write the table and plots; then the shipped vision student
# flies every Columns case from depth alone beside the multi-case teacher (Table I rows), and a strip of the depth
# frames it acted on, with its actions, shows the camera's view (runs/demo/student/*_depth_strip.png).
demo: $(STAMP)
	$(BIN)/pafl-eval assets/demo/columns_teacher --out runs/demo --no-wandb
	$(BIN)/pafl-table1 --worlds columns --policies teacher_pa student_pa --no-classical --out runs/demo/table1
	$(BIN)/pafl-eval assets/demo/columns_student eval.runs_per_case=1 eval.plots=false --out runs/demo/student --no-wandb --depth-strip

# Reproduce the shipped showcase teacher (Columns case 0 only, planner's drone).
train: $(STAMP)
	$(BIN)/pafl-train experiment=columns_case0_teacher

# Table I from the shipped checkpoints (assets/table1.yaml): every case of every world, 20 runs each.
table1: $(STAMP)
	$(BIN)/pafl-table1 --out runs/table1

# docs/results.md from the JSON its tables came from (docs/data/, assets/table3, assets/camera_study).
results: $(STAMP)
	$(BIN)/python -m pafl.cli.results

# Verify every manifest under assets/ (checkpoint sha256s, every directory named by one) and write assets/table1.yaml
# from the Table I manifests (docs/assets.md).
manifests: $(STAMP)
	$(BIN)/python -m pafl.cli.assets

# Retrain every Table I teacher from its recipe (configs/recipe/<world>/<policy>.yaml, one row after the other:
# hours), then the table. A row's finished stages are kept: run it again to go on where it stopped.
train-table1: $(STAMP)
	$(BIN)/pafl-table1 --train --out runs/table1_retrained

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

# Every policy of assets/generalise.yaml on the unseen test layouts of its drawn world (world.splits.test), beside
# the fixed-map Table I rows of its kind and the classical planner (on the first CLASSICAL_LAYOUTS layouts: one
# trajectory optimisation per case): runs/generalise/generalise.{json,md,png}, the test seed range above each table.
CLASSICAL_LAYOUTS ?= 8
generalise: $(STAMP)
	$(BIN)/pafl-generalise --classical-layouts $(CLASSICAL_LAYOUTS) --out runs/generalise

# Table III with statistics: SEEDS distillation seeds from each shipped teacher (PA and k_pa = 0) of each of WORLDS,
# every student and teacher flown RUNS times per case (default 50; on a drawn family, WORLDS=forest or rooms, once
# per case of its unseen test layouts); comparison.md/json (mean over seeds with its t interval, pooled Wilson
# interval) and a wandb Table run in runs/ablation/seeds_<worlds>. Finished seeds are kept (resumes). On a drawn
# family ROWS may add teacher_yaw (the hard-wired yaw baseline) and the route rows (state_nonpa_route teacher_route
# teacher_yaw_route: walls-only guiding paths, students told that route), HFOV="60 90" a student per field of view
# (for the rows of HFOV_ROWS only, where given); OUT: the study's folder instead.
SEEDS   ?= 3
WORLDS  ?= racing_mw
RUNS    ?=
ROWS    ?= state_nonpa teacher_pa
HFOV    ?=
HFOV_ROWS ?=
OUT     ?=
ablation: $(STAMP)
	$(BIN)/pafl-ablation --seeds $(SEEDS) --worlds $(WORLDS) $(if $(RUNS),--runs $(RUNS)) --rows $(ROWS) $(if $(HFOV),--hfov $(HFOV)) $(if $(HFOV_ROWS),--hfov-rows $(HFOV_ROWS)) $(if $(OUT),--out $(OUT)) --profile $(PROFILE) --launcher $(LAUNCHER)

# The teachers too: PA teacher vs k_pa = 0 teacher on Racing MW trained in one Hydra multirun, a student from each,
# then a comparison table. PROFILE=smoke shrinks the budget to minutes; LAUNCHER=joblib trains them side by side.
ablation-train: $(STAMP)
	$(BIN)/pafl-ablation --profile $(PROFILE) --launcher $(LAUNCHER)

# When does perception awareness matter? PA and k_pa = 0 students on Racing MW over horizontal field of view
# 60/90/120 deg x mount pitch 0/45 deg (12 students per seed: hours here); table and plot into docs/.
camera-study: $(STAMP)
	$(BIN)/pafl-camera-study --world racing_mw --hfov 60 90 120 --pitch 0 45 --seeds $(or $(CAMERA_SEEDS),1) --runs 50 --out runs/camera_study --docs docs --launcher $(LAUNCHER)

lint: $(STAMP)
	$(BIN)/ruff check pafl tests plugins

clean:
	rm -rf runs .pytest_cache
