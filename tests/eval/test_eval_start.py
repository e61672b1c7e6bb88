"""``eval.start``: every evaluated flight from one point of the guiding path (a diagnosis of where a policy fails)."""

from __future__ import annotations

import copy

import pytest
import torch

from pafl.eval.evaluate import markdown_table
from pafl.eval.flights import evaluation_env, fly_case
from pafl.training import validation_envs
from tests.helpers import composed


def _cfg(start):
    cfg = copy.deepcopy(composed())
    cfg["eval"]["start"] = start
    return cfg


def test_every_flight_starts_at_that_fraction_of_the_path_moving_along_its_tangent():
    env = evaluation_env(_cfg({"fraction": 0.5, "speed": 3.0}), 0, 3)
    st = env.dyn.state
    s = torch.full((3,), 0.5 * env.path.length)
    torch.testing.assert_close(env.s, s, atol=1e-4, rtol=0)
    torch.testing.assert_close(st.pos, env.path.point_at(s), atol=1e-5, rtol=0)  # exact: no start spread
    torch.testing.assert_close(st.vel, 3.0 * env.path.tangent_at(s), atol=1e-5, rtol=0)
    assert not env.from_case_start.any()
    p0 = st.pos.clone()
    env.step(env.dyn.hover_action(3))  # hover thrust holds gravity: one step moves it speed x dt along the tangent
    moved = env.dyn.state.pos - p0
    torch.testing.assert_close(moved, 3.0 * env.dt * env.path.tangent_at(s), atol=2e-3, rtol=0)


def test_no_start_flies_from_around_the_case_start_and_a_zero_speed_start_hovers():
    env = evaluation_env(_cfg(None), 0, 4)
    start = torch.tensor(env.world.case(0).start)
    assert ((env.dyn.state.pos - start).abs() <= env.cfg.start_spread + 1e-6).all()
    assert env.from_case_start.all()
    still = evaluation_env(_cfg({"fraction": 0.25}), 0, 2)
    assert (still.dyn.state.vel == 0).all()


def test_validation_flies_from_the_case_starts_whatever_eval_start_says():
    cfg = _cfg({"fraction": 0.5, "speed": 3.0})
    cfg["train"]["validate_runs"] = 2
    for env in validation_envs(cfg).values():
        assert env.from_case_start.all()


def test_a_hovering_policy_from_near_the_end_of_the_path_ends_where_it_started():
    env = evaluation_env(_cfg({"fraction": 0.8}), 0, 2)
    p0 = env.dyn.state.pos.clone()
    flights = fly_case(env, lambda obs: env.dyn.hover_action(env.num_envs))
    assert all(f.outcome == "time_out" for f in flights)
    for f, p in zip(flights, p0):
        torch.testing.assert_close(f.pos[0], p)
        assert float((f.pos[-1] - p).norm()) < 0.05


@pytest.mark.parametrize("start, match", [
    ({"fraction": 1.0}, r"eval.start: path_point: fraction=1.0 must be in \[0, 1\)"),
    ({"fraction": 0.5, "speed": -2.0}, r"eval.start: path_point: speed=-2.0 must be >= 0"),
    ({"fraction": 0.5, "sped": 2.0}, r"eval.start: unknown key\(s\) \['sped'\]"),
    (0.5, r"eval.start=0.5: give null"),
])
def test_a_bad_start_names_the_key(start, match):
    with pytest.raises(Exception, match=match):
        evaluation_env(_cfg(start), 0, 1)


def test_the_table_says_where_the_flights_started():
    row = {"world": "columns", "case": 0, "label": "teacher", "success_rate": 1.0, "time_mean_s": 0.5,
           "time_std_s": 0.0, "pmm_bound_s": 0.93, "paper_policy": "teacher_pa", "paper_time_s": 1.16,
           "paper_success_pct": 100}
    assert "eval.start" not in markdown_table([row])
    assert "{'fraction': 0.5, 'speed': 3.0} (eval.start)" in markdown_table([{**row, "start": {"fraction": 0.5,
                                                                                                "speed": 3.0}}])
