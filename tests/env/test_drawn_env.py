"""A FlightEnv over a bank of drawn layouts: each env collides with, sees and ranges its own layout; resets draw
new layouts; the perceiving teacher's observation holds no world position; fixed seeds rerun bit for bit."""

import copy

import pytest
import torch

from pafl.experiment import build_env
from tests.helpers import composed

SMALL = ("world=drawn_forest", "world.splits.train=[0,4]", "world.splits.val=[100000,2]",
         "world.splits.test=[200000,2]", "env.cases=all", "curriculum=none")


def _cfg(*extra):
    return copy.deepcopy(composed(*SMALL, *extra))


def test_each_env_collides_with_its_own_layout():
    env = build_env(_cfg(), num_envs=2)
    bank = env.world
    col = bank.layouts[0].geometry.cylinders[0]  # a column of layout 0
    inside = torch.tensor([float(col[0]), float(col[1]), 1.3])
    other = bank.layouts[1].geometry.sdf(inside[None])[0]
    assert float(other) > env.cfg.clearance, "the test needs a point clear in layout 1"
    env.slot[:] = torch.tensor([0, 2])  # env 0 flies layout 0's case 0, env 1 layout 1's case 0
    env.dyn.state.pos[:] = inside
    env._sdf_pos[:] = bank.geometry.sdf(env.dyn.state.pos, layout=env.layout)
    _, _, done, extras = env.step(env.dyn.hover_action(2))
    assert done.tolist() == [1.0, 0.0]
    assert extras["episode"]["Episode/crash"].tolist() == [1.0]


def test_resets_draw_new_layouts():
    env = build_env(_cfg(), num_envs=256)
    assert set(env.layout.tolist()) == {0, 1, 2, 3}
    assert env.num_groups == 2 and env.curriculum.num_cases == 2


def test_perceive_observation_has_no_world_position():
    env = build_env(_cfg("env.observation={name: perceive}"), num_envs=8)
    obs = env.get_observations()["teacher"]
    assert obs.shape == (8, 32 + 48) and env.num_obs == 80
    st = env.dyn.state
    from pafl.math3d import quat_to_matrix

    v_b = (st.vel[:, None, :] @ quat_to_matrix(st.quat)).squeeze(1)
    torch.testing.assert_close(obs[:, 0:3], v_b)
    ranges = obs[:, 32:]
    assert ((ranges > 0) & (ranges <= 5.0)).all()
    again = env.observation.ring.measure(st.pos, st.quat, env.layout)
    torch.testing.assert_close(ranges, again)


def test_perceive_without_the_path_keeps_only_the_next_target():
    """env.observation.path=false: v, R, omega, last action, the next target (body frame) and the ranges; the same
    numbers as the full set's, without γ, the path point, the tangent and the progress."""
    full = build_env(_cfg("env.observation={name: perceive}"), num_envs=4)
    bare = build_env(_cfg("env.observation={name: perceive}", "+env.observation.path=false"), num_envs=4)
    a, b = full.get_observations()["teacher"], bare.get_observations()["teacher"]
    assert b.shape == (4, 22 + 48) and bare.num_obs == 70
    torch.testing.assert_close(b[:, :22], a[:, :22])   # v, R, omega, last action, next target
    torch.testing.assert_close(b[:, 22:], a[:, 32:])   # the ranges
    with pytest.raises(ValueError, match="env.observation.path='no'"):
        build_env(_cfg("env.observation={name: perceive}", "+env.observation.path=no"), num_envs=2)


def test_reruns_are_bit_identical():
    def roll():
        torch.manual_seed(0)
        env = build_env(_cfg("env.observation={name: perceive}", "seed=3"), num_envs=64)
        out = []
        for _ in range(20):
            a = torch.rand(64, 4, generator=env.generator) * 2 - 1
            obs, r, d, _ = env.step(a)
            out.append(torch.cat((obs["teacher"].flatten(), r, d)))
        return torch.cat(out)

    assert torch.equal(roll(), roll())


@pytest.mark.pybullet
def test_a_bank_refuses_a_backend_with_its_own_collision_engine():
    pytest.importorskip("pybullet")
    with pytest.raises(ValueError, match="draws a layout per env"):
        build_env(_cfg("dynamics=pybullet"), num_envs=2)


def test_path_per_case_is_refused_on_a_bank():
    with pytest.raises(KeyError, match="path.per_case: world 'columns_forest-train' draws its layouts"):
        build_env(_cfg("path.per_case={0: {samples: 600}}"), num_envs=2)


def test_a_student_in_drawn_rooms_is_told_the_next_doorway_then_the_goal():
    """The student's next target in drawn rooms is what a navigation stack gives: the next doorway the case's guiding
    path passes, the goal once the last is behind (progress beyond it); the teacher's observation is unchanged."""
    from pafl.worlds.bank import doorway_via

    env = build_env(_cfg("world=drawn_rooms"), num_envs=4)
    env.reset()
    bank = env.world
    for i in range(4):
        c = env.cases[int(env.slot[i])]
        via = doorway_via(bank.layouts[bank.case_layout[c]], bank.cases[c])
        assert len(via) == 2  # three rooms in a row: two walls
        torch.testing.assert_close(env.next_route()[i], torch.tensor(via[0]))
    env.s = env._route_s[env.slot, 0] + 0.01  # past the first doorway
    for i in range(4):
        c = env.cases[int(env.slot[i])]
        torch.testing.assert_close(env.next_route()[i], torch.tensor(doorway_via(bank.layouts[bank.case_layout[c]],
                                                                                 bank.cases[c])[1]))
    env.s = env._route_s[env.slot, 1] + 0.01
    torch.testing.assert_close(env.next_route(), env.goal())
    torch.testing.assert_close(env.next_target(), env.goal())  # what the teacher observes: the goal throughout


def test_a_forest_has_no_route_but_its_targets():
    env = build_env(_cfg(), num_envs=3)
    assert env._route is None
    torch.testing.assert_close(env.next_route(), env.next_target())


def test_the_students_route_is_the_teachers_guiding_path_in_the_world_frame():
    """The student group's route (γ - p, path point - p, tangent, progress) holds the numbers of the state teacher's
    path part, world frame, with the same path search; the tangent is a unit vector."""
    from pafl.sensors import attach_camera

    cfg = _cfg("world=drawn_rooms", "world.route_around=structure", "sensor=depth", "env.obs_frame=world")
    env = build_env(cfg, num_envs=4)
    attach_camera(env, cfg)
    env.reset()
    for _ in range(3):
        env.step(env.dyn.hover_action(4))
    obs = env.get_observations()
    teacher, route = obs["teacher"], obs["student"][:, 22:]
    torch.testing.assert_close(route, teacher[:, 25:35])  # state: p v R omega action target, then these
    torch.testing.assert_close(route[:, 6:9].norm(dim=-1), torch.ones(4))
    assert ((route[:, 9] >= 0) & (route[:, 9] <= 1)).all()


@pytest.mark.parametrize("clearance", [0.0, 0.3])
def test_path_starts_keep_their_clearance_on_straight_forest_lines(clearance):
    """Straight start-goal lines (``world.route_around=structure``) cross columns: with the curriculum's
    ``clearance`` every path start lies that far from its own layout's obstacles (the rest start from their case
    start); without it some start in or against a column."""
    cfg = _cfg("world.route_around=structure", "curriculum=path_starts", "curriculum.fraction=1.0",
               "curriculum.max_progress=0.99", f"+curriculum.clearance={clearance}")
    env = build_env(cfg, num_envs=4096)
    env.reset_envs(torch.arange(4096))
    pos = env.dyn.state.pos
    sdf = env.world.geometry.sdf(pos, layout=env.layout)
    along = ~env.from_case_start
    if clearance > 0:
        assert 0.8 < along.float().mean() < 1.0, "most path starts are clear of the columns, some are not"
        assert (sdf[along] >= clearance).all()
        back = env.from_case_start  # turned back to their case start, within its spread
        assert (pos[back] - env._starts[env.slot[back]]).abs().max() <= env.cfg.start_spread + 1e-6
    else:
        assert along.all() and (sdf < 0.3).any()


def test_a_negative_path_start_clearance_is_refused():
    with pytest.raises(ValueError, match="clearance=-0.1"):
        build_env(_cfg("curriculum=path_starts", "+curriculum.clearance=-0.1"), num_envs=2)
