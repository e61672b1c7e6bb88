"""PaflRunner: deterministic validation at every checkpoint (validation.json, Eval/* scalars) and the annealed
trust region."""

from __future__ import annotations

import copy
import json
import math

import pytest

from pafl.runner import Anneal, PaflRunner, checkpoint_spread, load_validation
from pafl.training import make_anneal, make_validator, runner_config
from tests.helpers import composed


class _Alg:
    desired_kl, entropy_coef = 0.01, 0.005


def test_anneal_is_geometric_in_kl_and_linear_in_entropy():
    a, alg = Anneal(iterations=100, desired_kl=0.002, entropy_coef=0.0), _Alg()
    a.start_from(alg)
    a.apply(alg, 50)
    assert alg.desired_kl == pytest.approx(0.01 * math.sqrt(0.2))  # halfway in log space: 0.00447
    assert alg.entropy_coef == pytest.approx(0.0025)
    a.apply(alg, 250)  # held after the schedule
    assert alg.desired_kl == pytest.approx(0.002) and alg.entropy_coef == 0.0
    with pytest.raises(ValueError, match="train.anneal.desired_kl"):
        Anneal(10, desired_kl=0.0)


def test_anneal_restart_counts_from_the_iteration_a_resumed_run_starts_at():
    def annealed(restart: bool) -> _Alg:
        a, alg = Anneal(iterations=100, desired_kl=0.002, entropy_coef=0.0, restart=restart), _Alg()
        a.start_from(alg)
        a.begin(700)  # resumed from a run of 700 iterations
        a.apply(alg, 750)
        return alg

    kept, again = annealed(False), annealed(True)
    assert kept.desired_kl == pytest.approx(0.002) and kept.entropy_coef == 0.0  # long past the schedule
    assert again.desired_kl == pytest.approx(0.01 * math.sqrt(0.2))  # 50 of its own 100 iterations
    assert again.entropy_coef == pytest.approx(0.0025)
    cfg = composed("experiment=columns_teacher", "+train.anneal.restart=true")
    assert make_anneal(cfg).restart


def test_validation_runs_at_every_save_and_logs_eval_scalars(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    from pafl.experiment import build_env

    cfg = copy.deepcopy(composed("experiment=columns_teacher", "logger=tensorboard", "num_envs=16",
                                 "algo.num_steps_per_env=8", "algo.save_interval=1", "train.validate_runs=3"))
    env = build_env(cfg)
    runner = PaflRunner(env, runner_config(cfg, "t"), log_dir=str(tmp_path), validator=make_validator(cfg),
                        anneal=make_anneal(cfg))
    runner.learn(3)
    recs = load_validation(tmp_path)
    assert [r["iteration"] for r in recs] == [0, 1, 2]  # each save once (the final save repeats iteration 2)
    assert all(r["runs"] == 12 and set(r["cases"]) == {"0", "1", "2", "3"} for r in recs)  # 3 flights x 4 cases
    assert json.loads((tmp_path / "validation.json").read_text()) == recs
    acc = EventAccumulator(str(tmp_path))
    acc.Reload()
    tags = acc.Tags()["scalars"]
    assert {"Eval/success_rate", "Eval/success_case0", "Eval/success_case3", "Train/desired_kl"} <= set(tags)
    assert [e.step for e in acc.Scalars("Eval/success_rate")] == [0, 1, 2]
    spread = checkpoint_spread(tmp_path, last=5)
    assert spread["iterations"] == [0, 1, 2] and spread["spread_pts"] >= 0.0


def test_no_validation_when_switched_off():
    cfg = copy.deepcopy(composed("experiment=columns_teacher", "train.validate_runs=0"))
    assert make_validator(cfg) is None


def test_stop_when_ends_training_once_the_last_checkpoints_all_reach_the_bar(tmp_path):
    from pafl.experiment import build_env
    from pafl.runner import STOPPED_FILE, StopWhen

    cfg = copy.deepcopy(composed("experiment=columns_teacher", "num_envs=16", "algo.num_steps_per_env=4",
                                 "algo.save_interval=1", "train.validate_runs=1"))
    # a scripted validator: case 1 reaches 100 % from iteration 2 on, dips at 3, holds from 4
    rates = iter([0.5, 0.5, 1.0, 0.75, 1.0, 1.0, 1.0, 1.0])

    def validator(policy):
        r = next(rates)
        return {"success_rate": (1.0 + r) / 2, "runs": 2, "time_mean_s": 1.0, "cases": {"0": 1.0, "1": r}}

    runner = PaflRunner(build_env(cfg), runner_config(cfg, "t"), log_dir=str(tmp_path), validator=validator,
                        stop_when=StopWhen(success=1.0, checkpoints=2))
    runner.learn(8)
    assert [r["iteration"] for r in load_validation(tmp_path)] == [0, 1, 2, 3, 4, 5]  # 4 and 5 both at 100 %
    stopped = json.loads((tmp_path / STOPPED_FILE).read_text())
    assert stopped["iteration"] == 5 and stopped["checkpoint"] == "model_5.pt" and stopped["wall_s"] >= 0.0
    walls = [r["wall_s"] for r in load_validation(tmp_path)]  # each checkpoint's training seconds
    assert walls == sorted(walls) and 0.0 <= walls[0] and walls[-1] <= stopped["wall_s"]
    assert (tmp_path / "model_5.pt").is_file() and not (tmp_path / "model_6.pt").exists()
    assert runner.stopped == stopped
    rule = StopWhen(0.95, 3)
    recs = [{"iteration": i, "success_rate": 0.975, "cases": {"0": 1.0, "1": 0.95}} for i in range(3)]
    assert rule.reached(recs)
    assert not rule.reached(recs[:2])  # too few checkpoints
    assert not rule.reached(recs[:2] + [{"iteration": 2, "success_rate": 0.95, "cases": {"0": 1.0, "1": 0.9}}])
    assert rule.reached([{"iteration": 0, "success_rate": 0.96, "cases": {"0": 1.0, "1": 0.9}}] + recs[1:])
    assert not rule.reached([{"iteration": 0, "success_rate": 0.9, "cases": {"0": 1.0, "1": 0.8}}] + recs[1:])
    assert StopWhen(1.0, 2).first_reached(load_validation(tmp_path)) == 5
    assert rule.first_reached(recs[:2]) is None


def test_stop_when_bad_input_names_the_key(capsys):
    from pafl.training import make_stop_when

    with pytest.raises(ValueError, match="train.stop_when.success"):
        make_stop_when(composed("experiment=columns_teacher", "train.stop_when={success: 1.5}"))
    with pytest.raises(ValueError, match="train.stop_when: give success"):
        make_stop_when(composed("train.stop_when={checkpoints: 3}"))
    off = composed("experiment=columns_teacher", "train.stop_when={success: 1.0}", "train.validate_runs=0")
    assert make_stop_when(off) is None and "ignored with train.validate_runs=0" in capsys.readouterr().err
    cfg = composed("experiment=columns_teacher", "train.stop_when={success: 0.95, checkpoints: 5}")
    assert make_stop_when(cfg).checkpoints == 5
    with pytest.raises(ValueError, match="train.stop_when.time_over_pmm"):
        make_stop_when(composed("experiment=columns_teacher", "+train.stop_when.time_over_pmm=0.9"))
    timed = composed("experiment=columns_teacher", "+train.stop_when.time_over_pmm=1.25")
    assert make_stop_when(timed).time_over_pmm == 1.25


def test_stop_when_time_over_pmm_asks_the_newest_checkpoint_to_fly_every_case_fast_enough():
    from pafl.runner import StopWhen

    rule = StopWhen(0.95, 2, time_over_pmm=1.25)

    def rec(i, ratios):
        return {"iteration": i, "success_rate": 1.0, "cases": {"0": 1.0, "1": 1.0}, "case_time_over_pmm": ratios}

    assert rule.reached([rec(0, {"0": 1.4, "1": 1.4}), rec(1, {"0": 1.2, "1": 1.25})])  # only the newest is read
    assert not rule.reached([rec(0, {"0": 1.2, "1": 1.2}), rec(1, {"0": 1.2, "1": 1.26})])
    assert not rule.reached([rec(0, {"0": 1.2, "1": 1.2}), rec(1, {"0": 1.2, "1": None})])  # a case never flown
    assert StopWhen(0.95, 2).reached([rec(0, {"0": 1.4}), rec(1, {"0": 1.4})])  # no time bar asked
    assert rule.first_reached([rec(i, {"0": 1.5 - 0.1 * i, "1": 1.2}) for i in range(5)]) == 3
    assert rule.as_dict() == {"success": 0.95, "checkpoints": 2, "time_over_pmm": 1.25}
    assert "1.25 x its PMM bound" in rule.describe()
    with pytest.raises(ValueError, match="case_time_over_pmm"):
        rule.reached([{"iteration": i, "success_rate": 1.0, "cases": {"0": 1.0}} for i in range(2)])


def test_validation_record_has_per_case_times_and_their_ratio_to_the_pmm_bound(monkeypatch):
    from pafl.training import score_policy, validation_bounds

    cfg = composed("experiment=columns_teacher", "train.validate_runs=2", "eval.cases=[0,3]")
    bounds = validation_bounds(cfg, [0, 3])
    assert bounds[0] == pytest.approx(0.9266, abs=1e-3) and bounds[3] == pytest.approx(1.1277, abs=1e-3)

    class Flight:
        def __init__(self, success, time_s):
            self.success, self.time_s = success, time_s

    import pafl.eval.flights as flights

    flown = {"a": [Flight(True, 1.0), Flight(True, 1.2)], "b": [Flight(False, 0.3), Flight(False, 0.5)]}
    monkeypatch.setattr(flights, "fly_case", lambda env, policy: flown[env])
    r = score_policy({0: "a", 3: "b"}, None, bounds)
    assert r["cases"] == {"0": 1.0, "3": 0.0} and r["success_rate"] == 0.5
    assert r["case_times_s"] == {"0": pytest.approx(1.1), "3": None}
    assert r["case_time_over_pmm"]["0"] == pytest.approx(1.1 / bounds[0]) and r["case_time_over_pmm"]["3"] is None
