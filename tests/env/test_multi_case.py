"""Multi-case envs (env.cases): one batch holds envs of several cases, each on its own path, targets and curriculum."""

from __future__ import annotations

import copy

import pytest
import torch
import yaml

from pafl.curricula.cases import BalancedCases
from pafl.experiment import build_env
from pafl.path import GuidingPath, PathError
from pafl.registry import RegistryError
from pafl.worlds.world import MAPS_DIR
from tests.helpers import composed

N = 64


def _env(*overrides: str, n: int = N):
    return build_env(copy.deepcopy(composed(*overrides)), num_envs=n)


@pytest.fixture(scope="module")
def env():
    return _env("env.cases=all")


def test_batch_holds_several_cases_with_their_own_starts_and_goals(env):
    assert env.multi_case and env.cases == [0, 1, 2, 3]
    counts = env.slot.bincount(minlength=4)
    assert (counts > 0).all(), counts  # 64 uniform draws over 4 cases
    cases = [env.world.case(c) for c in env.cases]
    starts = torch.tensor([c.start for c in cases])[env.slot]
    goals = torch.tensor([c.goal for c in cases])[env.slot]
    assert ((env.dyn.state.pos - starts).abs() <= env.cfg.start_spread + 1e-5).all()
    torch.testing.assert_close(env.goal(), goals)
    obs = env.get_observations()["teacher"]
    assert obs.shape == (N, 35)  # the same shape as a single-case env: one policy flies every case
    torch.testing.assert_close(obs[:, 22:25], goals - env.dyn.state.pos)  # next target - p: each env's own goal


def test_each_env_progresses_along_its_own_path(env):
    env.reset()
    case = env.slot
    s0 = env.s.clone()
    ahead = (s0 + 1.0)
    st = env.dyn.state
    st.pos[:] = env.path.point_at(ahead, case)  # one metre further along each env's own path
    st.vel[:] = 0.0
    env._sdf_pos[:] = env.world.geometry.sdf(st.pos)
    env.step(env.dyn.hover_action(N))
    done_now = env.episode_length_buf == 0  # an env whose jump ended its episode was reset
    moved = ~done_now
    assert moved.sum() > N // 2
    torch.testing.assert_close(env.s[moved], ahead[moved], atol=0.05, rtol=0)
    # the same points projected onto another case's path are far from it
    other = (case + 1) % 4
    _, dist_other = env.path.project(st.pos, None, case=other)
    _, dist_own = env.path.project(st.pos, None, case=case)
    assert (dist_own[moved] < 0.05).all() and (dist_other[moved] > 0.5).float().mean() > 0.9


def test_stacked_paths_answer_like_each_path_alone(env):
    s = torch.linspace(0.0, 25.0, 40)
    for c, p in enumerate(env.path.paths):
        case = torch.full((40,), c, dtype=torch.long)
        torch.testing.assert_close(env.path.point_at(s, case), p.point_at(s))
        torch.testing.assert_close(env.path.tangent_at(s, case), p.tangent_at(s))
        pts = p.point_at(s) + 0.1
        torch.testing.assert_close(env.path.project(pts, None, case=case), p.project(pts))
    assert GuidingPath.stack([env.path.paths[0]]) is env.path.paths[0]


def test_single_case_form_is_unchanged():
    one = _env("env.case=2", n=8)
    also = _env("env.cases=[2]", n=8)
    assert not one.multi_case and one.cases == [2]
    torch.testing.assert_close(one.dyn.state.pos, also.dyn.state.pos)  # same draws: no case draw for one case
    torch.testing.assert_close(one.get_observations()["teacher"], also.get_observations()["teacher"])


def test_curriculum_keeps_a_share_per_case():
    e = _env("env.cases=[0,3]", "curriculum=path_starts", "curriculum.window=4", n=16)
    cur = e.curriculum
    assert cur.fractions == [0.5, 0.5]
    cur.update(torch.ones(4, dtype=torch.bool), torch.ones(4, dtype=torch.long))  # slot 1 (case 3) succeeds
    assert cur.fractions == [0.5, 0.25]
    assert "Curriculum/path_start_fraction_case1" in cur.state()


def test_moving_path_starts_follow_each_envs_own_path():
    e = _env("env.cases=[0,3]", "curriculum=path_starts", "curriculum.fraction=1.0", "curriculum.speed=6.0", n=32)
    assert set(e.slot.tolist()) == {0, 1}
    speed = e.dyn.state.vel.norm(dim=-1)
    assert (speed < 6.0).all() and speed.max() > 1.0
    tangent = e.path.tangent_at(e.s, e.slot)  # case 0 runs along +y, case 3 along the diagonal
    torch.testing.assert_close(e.dyn.state.vel, tangent * speed[:, None], atol=1e-5, rtol=0)


def test_balanced_sampler_draws_failing_cases_more():
    smp = BalancedCases(floor=0.1, ema=1.0)
    smp.setup(2, torch.device("cpu"))
    smp.update(torch.tensor([0, 0, 1, 1]), torch.tensor([True, True, False, False]))
    draws = smp.sample(4000, torch.Generator().manual_seed(0), torch.device("cpu"))
    share = float((draws == 1).float().mean())
    assert share == pytest.approx(1.1 / 1.2, abs=0.03)  # weights 0.1 (always succeeds) vs 1.1 (always fails)


def test_episode_stats_report_success_per_case(env):
    env.reset()
    st = env.dyn.state
    st.pos[:] = env.goal()  # every env at its own goal: all succeed on the next step
    env._sdf_pos[:] = env.world.geometry.sdf(st.pos)
    env.s[:] = env.path.length_of(env.slot, N) - 0.1
    _, _, done, extras = env.step(env.dyn.hover_action(N))
    assert done.all()
    ep = extras["episode"]
    assert float(ep["Episode/success"].mean()) == 1.0
    for c in env.cases:
        assert f"Episode/success_case{c}" in ep


@pytest.mark.parametrize("spec, words", [("[7]", ["env.cases", "case 7", "0..3"]),
                                          ("[]", ["env.cases", "empty"]),
                                          ("[0,0]", ["env.cases", "twice"]),
                                          ("some", ["env.cases", "all"])])
def test_bad_cases_name_the_key_and_case(spec, words):
    with pytest.raises(RegistryError) as e:
        _env(f"env.cases={spec}", n=2)
    for w in words:
        assert w in str(e.value)


def test_a_case_no_path_reaches_names_the_key_and_case(tmp_path):
    spec = yaml.safe_load((MAPS_DIR / "columns.yaml").read_text())
    spec["name"] = "columns_blocked"
    goal = spec["cases"][2]["goal"]
    spec["obstacles"]["cylinders"].append([goal[0], goal[1], 0.3, 0.0, 2.8])  # a column on case 2's goal
    f = tmp_path / "blocked.yaml"
    f.write_text(yaml.safe_dump(spec))
    with pytest.raises(PathError) as e:
        _env("env.cases=all", f"world.file={f}", n=2)
    assert "env.cases" in str(e.value) and "case 2" in str(e.value)


def test_body_frame_observation_sees_the_goal_ahead():
    """Columns case 0 starts yawed 90° (facing +y) with its goal 13.5 m along +y: in the body frame the goal is
    straight ahead, (13.5, 0, 0) up to the start spread; the world-frame view says (0, 13.5, 0)."""
    world = _env("env.obs_frame=world", "env.start_spread=0.0", n=2)
    body = _env("env.obs_frame=body", "env.start_spread=0.0", n=2)
    tw, tb = world.get_observations()["teacher"], body.get_observations()["teacher"]
    torch.testing.assert_close(tw[:, 22:25], torch.tensor([[0.0, 13.5, 0.0]] * 2), atol=1e-4, rtol=0)
    torch.testing.assert_close(tb[:, 22:25], torch.tensor([[13.5, 0.0, 0.0]] * 2), atol=1e-4, rtol=0)
    torch.testing.assert_close(tb[:, :3], tw[:, :3])  # position stays in the world frame
    with pytest.raises(ValueError, match="env.obs_frame"):
        _env("env.obs_frame=camera", n=2)


def test_case_frame_makes_straight_cases_alike():
    """In the case frame, Columns case 0 (yaw 90°, +y) and case 1 (yaw 0°, +x), both 13.5 m straight, start as the
    with the same state and goal: at the origin, level, goal 13.5 m ahead along x."""
    obs = {c: _env("env.obs_frame=case", "env.start_spread=0.0", f"env.case={c}", n=1).get_observations()["teacher"]
           for c in (0, 1)}
    torch.testing.assert_close(obs[0][:, 22:25], torch.tensor([[13.5, 0.0, 0.0]]), atol=1e-4, rtol=0)
    torch.testing.assert_close(obs[0][:, :3], torch.zeros(1, 3), atol=1e-5, rtol=0)  # p relative to the case start
    torch.testing.assert_close(obs[0][:, 6:15], torch.eye(3).reshape(1, 9), atol=1e-5, rtol=0)  # R: level, along x
    # p, v, R, omega, last action and the goal alike; γ and the path differ with each case's columns
    torch.testing.assert_close(obs[0][:, :25], obs[1][:, :25], atol=1e-4, rtol=0)


def test_focused_path_starts_go_just_before_where_each_cases_failures_ended():
    """Failed episodes that ended at 0.6 of case 3's path (and successes anywhere) steer case 3's focused starts
    into [0.6 - lead, 0.6); case 0, with no failure remembered, keeps its uniform starts; and the env reports
    the episodes that end in failure."""
    e = _env("env.cases=[0,3]", "curriculum=path_starts", "curriculum.fraction=1.0", "curriculum.focus=1.0",
             "curriculum.focus_lead=0.1", n=64)
    cur = e.curriculum
    cur.episode_ends(torch.tensor([0.6, 0.6, 0.2]), torch.tensor([False, False, True]), torch.tensor([1, 1, 1]))
    assert cur._failures == [[], [pytest.approx(0.6)] * 2]  # the success is not a failure
    slot = torch.tensor([0, 1] * 200)
    along, frac = cur.along_path(400, torch.Generator().manual_seed(0), torch.device("cpu"), slot)
    assert along.all()
    f3, f0 = frac[slot == 1], frac[slot == 0]
    assert ((f3 >= 0.5 - 1e-6) & (f3 < 0.6)).all()
    assert f0.min() < 0.3 and f0.max() > 0.7  # uniform on [0, 0.9)
    e.reset_envs(torch.arange(64))
    on3 = e.slot == 1
    frac_now = e.s / e.path.length_of(e.slot, 64)
    assert ((frac_now[on3] > 0.5 - 0.02) & (frac_now[on3] < 0.6 + 0.02)).all()  # projected back onto the path
    # the env feeds it: every env put below the floor, so each episode ends out of bounds on the next step
    e.dyn.state.pos[:] = torch.tensor([0.0, 0.0, -5.0])  # below the floor: out of bounds on the next step
    e.step(e.dyn.hover_action(64))
    assert len(cur._failures[0]) + len(cur._failures[1]) > 2
    assert cur._failures[1][:2] == [pytest.approx(0.6)] * 2


def test_focus_must_be_a_share():
    with pytest.raises(ValueError, match="focus=1.5"):
        _env("curriculum=path_starts", "curriculum.focus=1.5")
