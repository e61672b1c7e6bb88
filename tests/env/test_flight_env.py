"""FlightEnv: observations, NaN safety, crash / success / time-out endings, auto-reset, seeding."""

from __future__ import annotations

import copy
import math

import pytest
import torch

from pafl.env.flight_env import OBS_GROUP
from pafl.experiment import build_env
from pafl.math3d import quat_to_matrix
from tests.helpers import composed

N = 8


def _env(*overrides: str, n: int = N, seed: int | None = None):
    return build_env(copy.deepcopy(composed(*overrides)), num_envs=n, seed=seed)


def _hover(env) -> torch.Tensor:
    return env.dyn.hover_action(env.num_envs)


def _place(env, i: int, pos, vel=(0.0, 0.0, 0.0)) -> None:
    """Put env ``i`` at ``pos`` with ``vel`` (level, body rates 0) and make its progress consistent."""
    st = env.dyn.state
    st.pos[i] = torch.tensor(pos)
    st.vel[i] = torch.tensor(vel)
    st.omega[i] = 0.0
    s, _ = env.path.project(st.pos[i : i + 1])
    env.s[i] = s[0]
    env.gamma_s[i] = (s[0] + env.cfg.gamma.start).clamp(max=env.path.length)


@pytest.fixture(scope="module")
def columns_env():
    return _env()


def test_teacher_obs_layout(columns_env):
    env = columns_env
    env.reset()
    obs = env.get_observations()[OBS_GROUP]
    assert obs.shape == (N, 35) == (env.num_envs, env.num_obs) and obs.dtype == torch.float32
    assert torch.isfinite(obs).all()
    st = env.dyn.state
    torch.testing.assert_close(obs[:, 0:3], st.pos)
    torch.testing.assert_close(obs[:, 3:6], st.vel)
    torch.testing.assert_close(obs[:, 6:15], quat_to_matrix(st.quat).reshape(N, 9))
    torch.testing.assert_close(obs[:, 18:22], _hover(env))  # last action after a reset: hover
    goal = torch.tensor(env.case.goal)
    torch.testing.assert_close(obs[:, 22:25], goal - st.pos)  # next target (Columns: the goal)
    torch.testing.assert_close(obs[:, 31:34].norm(dim=-1), torch.ones(N))  # unit path tangent
    # starts drawn in the cube of start_spread around the case start
    assert ((st.pos - torch.tensor(env.case.start)).abs() <= env.cfg.start_spread + 1e-6).all()
    assert (obs[:, 34] >= 0).all() and (obs[:, 34] < 0.1).all()  # progress fraction


def test_hover_step_is_finite_and_not_done(columns_env):
    env = columns_env
    env.reset()
    obs, rew, done, extras = env.step(_hover(env))
    assert torch.isfinite(obs[OBS_GROUP]).all() and torch.isfinite(rew).all()
    assert (done == 0).all() and not extras["time_outs"].any() and "episode" not in extras
    assert (env.episode_length_buf == 1).all()


def test_nan_actions_never_reach_the_learner():
    env = _env()
    seen = {}
    step = env.dyn.step

    def spy(thrust, rates):
        seen["thrust"], seen["rates"] = thrust.clone(), rates.clone()
        step(thrust, rates)

    env.dyn.step = spy
    a = torch.zeros(N, 4)
    a[0, 1] = float("nan")
    a[3] = float("inf")
    a[5, 0] = -float("inf")
    obs, rew, done, extras = env.step(a)
    bad = torch.zeros(N, dtype=torch.bool)
    bad[[0, 3, 5]] = True
    # the dynamics saw hover in place of the non-finite rows, the given action elsewhere
    torch.testing.assert_close(seen["thrust"][bad], torch.full((3,), env.dyn.quad.hover_thrust))
    assert (seen["rates"][bad] == 0).all()
    torch.testing.assert_close(seen["thrust"][~bad], torch.full((5,), 2 * env.dyn.quad.thrust_max))
    assert torch.isfinite(obs[OBS_GROUP]).all() and torch.isfinite(rew).all()
    assert (rew[bad] == 0).all()
    assert env.nonfinite_resets == 3
    assert done[bad].eq(1).all() and done[~bad].eq(0).all()
    assert extras["time_outs"][bad].all()
    for v in extras["episode"].values():
        assert torch.isfinite(v).all()
    # a second bad step adds to the count
    a = torch.zeros(N, 4)
    a[1] = float("nan")
    env.step(a)
    assert env.nonfinite_resets == 4


def test_logged_nonfinite_resets_include_this_step():
    env = _env()
    a = torch.zeros(N, 4)
    a[0] = float("nan")
    _, _, _, extras = env.step(a)
    assert float(extras["episode"]["Env/nonfinite_resets"][0]) == env.nonfinite_resets == 1


def test_flying_into_a_column_crashes_and_resets():
    env = _env()
    column = env.world.geometry.cylinders[0, :2].tolist()  # Columns: (0.0001, 0), r 0.1, beside case 0's line
    _place(env, 0, (column[0], column[1] - 0.35, 1.3), vel=(0.0, 10.0, 0.0))  # 0.25 from its surface
    assert float(env.world.geometry.sdf(env.dyn.state.pos[:1])) == pytest.approx(0.25, abs=1e-4)
    env.episode_length_buf[:] = 7
    obs, rew, done, extras = env.step(_hover(env))
    assert float(done[0]) == 1.0 and not bool(extras["time_outs"][0])
    assert (done[1:] == 0).all()
    ep = extras["episode"]
    assert ep["Episode/crash"].tolist() == [1.0] and ep["Episode/success"].tolist() == [0.0]
    assert ep["Episode/out_of_bounds"].tolist() == [0.0]
    assert float(rew[0]) < -4.0  # k_obs * penalty = -5 dominates
    # auto-reset: env 0 starts a new episode at the case start, the others go on
    assert int(env.episode_length_buf[0]) == 0 and (env.episode_length_buf[1:] == 8).all()
    p0 = env.dyn.state.pos[0]
    assert ((p0 - torch.tensor(env.case.start)).abs() <= env.cfg.start_spread + 1e-6).all()
    torch.testing.assert_close(obs[OBS_GROUP][0, :3], p0)
    assert (env.terminal_pos[0] - torch.tensor([column[0], column[1] - 0.15, 1.3])).norm() < 0.02


def test_passing_through_a_column_in_one_step_is_a_crash():
    env = _env()
    column = env.world.geometry.cylinders[0, :2].tolist()
    _place(env, 0, (column[0], column[1] - 0.5, 1.3), vel=(0.0, 40.0, 0.0))  # lands 0.3 past the axis
    _, _, done, extras = env.step(_hover(env))
    assert float(done[0]) == 1.0 and extras["episode"]["Episode/crash"].tolist() == [1.0]


def test_leaving_the_bounds_ends_the_episode():
    env = _env()
    _place(env, 2, (9.95, 0.5, 1.3), vel=(5.0, 0.0, 0.0))
    _, _, done, extras = env.step(_hover(env))
    assert float(done[2]) == 1.0
    assert extras["episode"]["Episode/out_of_bounds"].tolist() == [1.0]


def test_reaching_the_goal_is_a_success():
    env = _env()
    goal = torch.tensor(env.case.goal)
    back = env.path.tangent_at(torch.tensor([env.path.length]))[0]
    _place(env, 1, (goal - 0.45 * back).tolist(), vel=(10.0 * back).tolist())  # ends 0.25 short: within 0.3
    assert int(env.target_idx[1]) == 0
    obs, rew, done, extras = env.step(_hover(env))
    assert float(done[1]) == 1.0 and not bool(extras["time_outs"][1])
    ep = extras["episode"]
    assert ep["Episode/success"].tolist() == [1.0] and ep["Episode/crash"].tolist() == [0.0]
    assert float(rew[1]) > 30.0  # success weight 30 plus the waypoint reward
    assert ep["Episode/flight_time_s"].tolist() == pytest.approx([env.dt])
    assert int(env.target_idx[1]) == 0 and int(env.episode_length_buf[1]) == 0  # reset for the next one


def test_time_out_is_reported():
    env = _env("env.episode_time_s=0.1")
    assert env.max_episode_length == 5
    for _ in range(4):
        _, _, done, extras = env.step(_hover(env))
        assert (done == 0).all() and not extras["time_outs"].any()
    _, _, done, extras = env.step(_hover(env))
    assert (done == 1).all() and extras["time_outs"].all()
    assert extras["episode"]["Episode/time_out"].tolist() == [1.0] * N
    assert (env.episode_length_buf == 0).all()


def test_path_starts_curriculum_starts_on_the_path():
    env = _env("curriculum=path_starts", "curriculum.fraction=1.0")
    st = env.dyn.state
    on_path = env.path.point_at(env.s)
    torch.testing.assert_close(st.pos, on_path, atol=1e-4, rtol=0)
    assert not env.from_case_start.any()
    assert (env.s >= 0).all() and (env.s < 0.9 * env.path.length + 1e-4).all()
    assert (env.target_idx == torch.searchsorted(env.target_s, env.s.contiguous(), right=True)).all()


def test_path_starts_at_speed_fly_along_the_path_tangent():
    hover = _env("curriculum=path_starts", "curriculum.fraction=1.0", seed=5)
    assert (hover.dyn.state.vel == 0).all()
    env = _env("curriculum=path_starts", "curriculum.fraction=1.0", "curriculum.speed=8.0", seed=5)
    st = env.dyn.state
    torch.testing.assert_close(st.pos, hover.dyn.state.pos)  # the same starts: the speeds are drawn after them
    speed = st.vel.norm(dim=-1)
    assert (speed < 8.0).all() and speed.max() > 4.0 and speed.min() < 4.0
    tangent = env.path.tangent_at(env.s)
    torch.testing.assert_close(st.vel, tangent * speed[:, None], atol=1e-5, rtol=0)
    s0 = env.s.clone()
    _, _, done, _ = env.step(_hover(env))  # one step: each start gains about its speed x dt of arc length
    gained = env.s - s0
    fast = (speed > 2.0) & (done == 0)
    assert fast.sum() > N // 4
    assert (gained[fast] > 0.5 * speed[fast] * env.dt).all()


def test_path_starts_speed_must_not_be_negative():
    with pytest.raises(ValueError, match="speed=-1.0 must be >= 0"):
        _env("curriculum=path_starts", "curriculum.speed=-1.0")


def test_same_seed_same_flight_other_seed_other_starts():
    a, b, c = _env(seed=3), _env(seed=3), _env(seed=4)
    oa, ob = a.get_observations()[OBS_GROUP], b.get_observations()[OBS_GROUP]
    assert torch.equal(oa, ob)
    assert not torch.equal(oa, c.get_observations()[OBS_GROUP])
    g = torch.Generator().manual_seed(0)
    for _ in range(15):
        act = (torch.rand(N, 4, generator=g) * 2 - 1) * 0.3 + _hover(a)
        ra, rb = a.step(act), b.step(act)
        assert torch.equal(ra[0][OBS_GROUP], rb[0][OBS_GROUP])
        assert torch.equal(ra[1], rb[1]) and torch.equal(ra[2], rb[2])


def test_every_start_in_the_spread_is_out_of_contact():
    """Starts are drawn in a cube of start_spread around each case start: none may begin in contact."""
    from tests.helpers import SHIPPED_MAPS, shipped_world

    env_cfg = composed()["env"]
    g = torch.linspace(-env_cfg["start_spread"], env_cfg["start_spread"], 9)
    cube = torch.stack(torch.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    for name in SHIPPED_MAPS:
        w = shipped_world(name)
        for case in w.cases:
            pts = torch.tensor(case.start) + cube
            assert float(w.geometry.sdf(pts).min()) > env_cfg["clearance"] + 0.05, (name, case.name)
            assert w.inside_bounds(pts).all()


@pytest.fixture(scope="module")
def mw_env():
    return _env("experiment=racing_mw_teacher", n=4)


def test_a_gate_passed_off_centre_counts_and_pays_by_the_offset(mw_env):
    env = mw_env
    env.reset()
    gate = env.case.gates[0]  # gate1_circ: inner radius 0.75 m, traversal along +x
    c = torch.tensor(gate.center)
    _place(env, 0, (c + torch.tensor([-0.1, 0.5, 0.0])).tolist(), vel=(10.0, 0.0, 0.0))
    env.target_idx[0] = 0
    before = float(env.rewards.episode_sums["waypoint"][0])
    _, _, done, _ = env.step(_hover(env))  # 0.2 m along +x: through the disc 0.5 m beside its centre
    assert float(done[0]) == 0.0 and int(env.target_idx[0]) == 1
    paid = float(env.rewards.episode_sums["waypoint"][0]) - before
    assert paid == pytest.approx(5.5 * math.exp(-0.5 / 0.3), rel=0.05)  # k_wp exp(-offset / waypoint_radius)
    # 1.2 m beside the centre (outside the ring, clear of it) the same step crosses the plane: not passed
    _place(env, 2, (c + torch.tensor([-0.1, 1.2, 0.0])).tolist(), vel=(10.0, 0.0, 0.0))
    env.target_idx[2] = 0
    _, _, done, _ = env.step(_hover(env))
    assert float(done[2]) == 0.0 and int(env.target_idx[2]) == 0


def test_progress_past_an_unreached_waypoint_ends_the_episode_as_missed(mw_env):
    env = mw_env
    env.reset()
    s_past = float(env.target_s[0]) + 1.5  # 1.5 m of path beyond gate 1 (miss_margin 1.0 m)
    p = env.path.point_at(torch.tensor([s_past]))[0]
    _place(env, 1, p.tolist())
    env.target_idx[1] = 0
    _, _, done, extras = env.step(_hover(env))
    assert float(done[1]) == 1.0 and not bool(extras["time_outs"][1])
    ep = extras["episode"]
    assert ep["Episode/missed_waypoint"].tolist() == [1.0] and ep["Episode/crash"].tolist() == [0.0]


def test_a_priced_miss_costs_its_weight_on_the_step_it_ends_the_episode_and_nothing_before():
    """reward.terms.missed_waypoint prices a miss: the same steps flown with the term at -5 and without it differ
    by exactly -5 on the env that misses gate 1, on that step only, and by 0 on the envs that do not."""
    rewards = []
    for extra in ((), ("+reward.terms.missed_waypoint.weight=-5.0",)):
        env = _env("experiment=racing_mw_nopa", *extra, n=4, seed=0)
        env.reset()
        env.target_idx[:] = 0
        s_gate = float(env.target_s[0])
        # env 1 sits 0.9 m of path past gate 1 (not yet missed: miss_margin 1.0 m), then moves on past 1.0 m
        p = env.path.point_at(torch.tensor([s_gate + 0.9]))[0]
        tangent = env.path.point_at(torch.tensor([s_gate + 1.4]))[0] - p
        _place(env, 1, p.tolist(), vel=(tangent / tangent.norm() * (0.07 / env.dt)).tolist())  # ~0.07 m a step
        for i in (0, 2, 3):  # the others hover 1-3 m along the path, short of gate 1
            _place(env, i, env.path.point_at(torch.tensor([float(i)]))[0].tolist())
        steps = []
        for _ in range(2):
            _, r, done, _ = env.step(_hover(env))
            steps.append((r.clone(), done.clone()))
        rewards.append(steps)
    (r0_off, d0_off), (r1_off, d1_off) = rewards[0]
    (r0_on, _), (r1_on, d1_on) = rewards[1]
    assert float(d0_off[1]) == 0.0 and float(d1_off[1]) == 1.0 and float(d1_on[1]) == 1.0  # missed on step 2
    assert torch.allclose(r0_on, r0_off)  # step 1: nobody missed, nothing paid
    diff = r1_on - r1_off
    assert float(diff[1]) == pytest.approx(-5.0, abs=1e-5)
    assert torch.allclose(diff[[0, 2, 3]], torch.zeros(3), atol=1e-6)
