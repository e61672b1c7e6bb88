"""The classical policy flown by the standard evaluation: a smoke row, the pafl-eval path, the registry
entries, and the bad inputs (time scale, controller name, planner key)."""

import copy

import pytest

from pafl.classical.evaluation import classical_config, evaluate_classical, label_for, safe_time_scale
from pafl.classical.policy import policy_loader
from pafl.eval.flights import evaluation_env
from pafl.registry import CONTROLLERS, POLICIES, RegistryError
from tests.helpers import composed


def _cfg(*overrides: str) -> dict:
    cfg = copy.deepcopy(composed("policy=classical", "logger=none", *overrides))
    cfg["eval"].update({"runs_per_case": 2, "cases": [0], "plots": False})
    return cfg


def test_registered():
    assert "classical" in POLICIES and "geometric" in CONTROLLERS
    assert composed("policy=classical")["policy"]["controller"]["name"] == "geometric"
    assert composed().get("policy") is None  # nothing changes for a checkpoint's config


def test_smoke_row_columns_case0(tmp_path):
    rows = evaluate_classical(_cfg(), tmp_path, time_scale=1.5)
    (r,) = rows
    assert r["label"] == "classical-x1.5" and r["time_scale"] == 1.5 and r["runs"] == 2
    assert r["plan_time_s"] == pytest.approx(r["pmm_bound_s"], rel=0.10)  # the bar: within 10 % of the bound
    assert r["success_rate"] == 1.0  # deterministic starts (seed + 1000), measured 20 of 20 at this scale
    assert r["time_mean_s"] > 1.3 * r["plan_time_s"]  # flown slower than the plan, as asked
    assert r["paper_policy"] == "classical" and r["paper_success_pct"] == "25"  # SB-MPC's Columns case 0
    assert (tmp_path / "results.json").is_file() and "classical-x1.5" in (tmp_path / "table.md").read_text()


@pytest.mark.slow
def test_safe_time_scale_stops_at_the_first_scale_reaching_the_target(tmp_path):
    (r,) = safe_time_scale(_cfg(), tmp_path, grid=(1.0, 1.5, 2.0))
    assert r["scale_search"] == {1.0: 0.0, 1.5: 1.0}  # 2.0 is never flown
    assert r["safe_time_scale"] == 1.5 and r["label"] == "classical-safe"
    assert (tmp_path / "safe.json").is_file()


def test_pafl_eval_flies_the_policy(tmp_path, capsys):
    from pafl.cli.evaluate import main

    main(["--policy", "classical", "eval.cases=[0]", "eval.runs_per_case=2", "eval.plots=false",
          "policy.time_scale=1.5", "--out", str(tmp_path)])
    assert "classical-x1.5" in capsys.readouterr().out


def test_a_time_scale_below_one_names_the_key():
    cfg = _cfg("policy.time_scale=0.9")
    env = evaluation_env(cfg, 0, 2)
    with pytest.raises(ValueError, match="policy.time_scale"):
        policy_loader(cfg, None, env)
    with pytest.raises(ValueError, match="grid"):
        safe_time_scale(cfg, "unused", grid=(0.5, 1.0))


def test_an_unknown_controller_names_the_key_and_the_choices():
    cfg = _cfg("policy.controller.name=mpc")
    env = evaluation_env(cfg, 0, 2)
    with pytest.raises(RegistryError, match=r"policy.controller.*'mpc'.*geometric"):
        policy_loader(cfg, None, env)


def test_an_unknown_planner_key_names_it():
    cfg = _cfg("+policy.planner.segmnts=4")
    env = evaluation_env(cfg, 0, 2)
    with pytest.raises(ValueError, match=r"policy.planner.*segmnts"):
        policy_loader(cfg, None, env)


def test_classical_config_fills_the_section_and_the_paper_column():
    cfg = classical_config(composed(), time_scale=1.2)
    assert cfg["policy"]["name"] == "classical" and cfg["policy"]["time_scale"] == 1.2
    assert cfg["eval"]["paper"] == "classical" and label_for(1.0) == "classical"


def test_plans_are_cached_per_guiding_path():
    """Two evaluation envs of one case that differ only in their guiding path (path.seed) get a plan each: the
    'path' mode puts its via balls on the path, so a plan cached for one path is not the other's."""
    from pafl.classical.policy import _PLANS

    cfgs = [_cfg(), _cfg("path.seed=1")]
    envs = [evaluation_env(c, 0, 1) for c in cfgs]
    assert not envs[0].path.vertices.equal(envs[1].path.vertices)
    before = len(_PLANS)
    policy_loader(cfgs[0], None, envs[0])
    after_first = len(_PLANS)
    policy_loader(cfgs[0], None, evaluation_env(cfgs[0], 0, 1))  # the same path again: served from the cache
    assert len(_PLANS) == after_first
    policy_loader(cfgs[1], None, envs[1])
    assert len(_PLANS) == after_first + 1 and after_first >= before
