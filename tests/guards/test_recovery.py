"""Guards: the watcher on hand-made unsafe states, latching, the brake-and-hover controller, and
guarded evaluation (interventions counted, no preventable crash)."""

from __future__ import annotations

import copy
import math

import pytest
import torch
import yaml

from pafl.dynamics import QuadState
from pafl.env.flight_env import OBS_GROUP
from pafl.eval.evaluate import markdown_table
from pafl.eval.flights import CaseResult, evaluation_env, fly_case
from pafl.guards import REASONS, Guard, NoGuard, build_guard
from pafl.guards.recovery import RecoveryGuard
from pafl.math3d import body_z, quat_from_yaw
from pafl.registry import DYNAMICS, GUARDS, RegistryError
from pafl.worlds.world import World, geometry_from_lists
from tests.helpers import CONFIGS, composed, quad_params, shipped_world

TILT, LOW, CONTACT = (1 << REASONS.index(r) for r in ("tilt", "low", "contact"))
RECOVERY = yaml.safe_load((CONFIGS / "guard" / "recovery.yaml").read_text())
COLUMN = (2.0, 0.0)  # the one column of the test world, r = 0.1


def _world(columns=((*COLUMN, 0.1, 0.0, 3.0),)) -> World:
    return World("test", geometry_from_lists([list(c) for c in columns], [], []), (-20.0, -20.0, 0.0),
                 (20.0, 20.0, 5.0), [])


def _guard(n: int, world: World | None = None) -> RecoveryGuard:
    return build_guard(RECOVERY, quad_params(), world or _world(), n)


def _state(pos, vel=None, quat=None) -> QuadState:
    n = len(pos)
    s = QuadState.zeros(n, "cpu")
    s.pos = torch.tensor(pos, dtype=torch.float32)
    if vel is not None:
        s.vel = torch.tensor(vel, dtype=torch.float32)
    if quat is not None:
        s.quat = quat
    return s


def _roll(deg: float) -> torch.Tensor:
    h = math.radians(deg) / 2
    return torch.tensor([math.cos(h), math.sin(h), 0.0, 0.0])


def test_registered_and_built_from_config():
    assert {"none", "recovery"} <= set(GUARDS.names())
    assert isinstance(build_guard(None, quad_params(), _world(), 2), NoGuard)  # runs without the section
    assert isinstance(build_guard({"name": "none"}, quad_params(), _world(), 2), NoGuard)
    assert isinstance(_guard(2), RecoveryGuard)
    with pytest.raises(RegistryError, match="horizon"):
        build_guard({"name": "recovery", "horizon": 0.3}, quad_params(), _world(), 2)
    assert set(composed("guard=recovery")["guard"]) == set(RECOVERY)


def test_watcher_on_hand_made_states():
    g = _guard(8)
    s = _state(
        [[-5.0, 5.0, 1.5],   # hover in open space: safe
         [-5.0, 5.0, 1.5],   # tilted 120 deg
         [-5.0, 5.0, 0.3],   # low and descending
         [-5.0, 5.0, 0.3],   # low but climbing: safe
         [-5.0, 5.0, 1.0],   # descending fast: below min_height within the horizon
         [0.0, 0.0, 1.5],    # 10 m/s at the column 2 m ahead: contact in 0.18 s
         [0.0, 0.0, 1.5],    # same speed, heading away from it: safe
         [0.0, 0.4, 1.5]],   # passing the column 0.4 m to the side (clear by 0.3 m): safe
        vel=[[0, 0, 0], [0, 0, 0], [0, 0, -0.5], [0, 0, 0.5], [0, 0, -2.0], [10.0, 0, 0], [-10.0, 0, 0], [10.0, 0, 0]],
        quat=torch.stack([_roll(120.0) if i == 1 else torch.tensor([1.0, 0, 0, 0]) for i in range(8)]))
    assert g.watch(s).tolist() == [0, TILT, LOW, 0, LOW, CONTACT, 0, 0]
    assert Guard.reasons(TILT | CONTACT) == ["tilt", "contact"]


def test_take_over_latches_until_reset_and_measures_the_margin():
    g = _guard(2)
    policy = torch.full((2, 4), 0.5)
    unsafe = _state([[0.0, 0.0, 1.5], [-5.0, 5.0, 1.5]], vel=[[10.0, 0, 0], [0, 0, 0]])
    action, override = g(unsafe, policy)
    assert override.tolist() == [True, False] and g.reason.tolist() == [CONTACT, 0]
    assert torch.equal(action[1], policy[1]) and not torch.equal(action[0], policy[0])
    # 1.75 m to contact; least stop from 10 m/s level: a_brake = sqrt(a_max^2 - g^2) = 31.4 m/s^2, the
    # thrust axis turns atan(31.4 / 9.81) = 1.27 rad at 10 rad/s (1.27 m flown meanwhile),
    # then 10^2 / (2 a_brake) = 1.59 m: too late to stop, margin -1.1 m
    a_brake = math.sqrt((4 * 7.0 / 0.85) ** 2 - 9.81**2)
    stop = 10.0 * math.atan2(a_brake, 9.81) / 10.0 + 100.0 / (2 * a_brake)
    assert float(g.margin[0]) == pytest.approx(1.75 - stop, abs=0.06)
    safe = _state([[-5.0, 5.0, 1.5], [-5.0, 5.0, 1.5]])
    _, override = g(safe, policy)
    assert override.tolist() == [True, False]  # latched: a safe state does not hand control back
    g.reset(torch.tensor([0]))
    _, override = g(safe, policy)
    assert override.tolist() == [False, False] and math.isnan(float(g.margin[0]))


@pytest.mark.parametrize("backend", ["analytic", pytest.param("pybullet", marks=pytest.mark.pybullet)])
def test_recovery_brakes_and_hovers(backend):
    if backend == "pybullet":
        pytest.importorskip("pybullet")
    q = quad_params()
    n = 3
    world = _world(columns=())
    g = _guard(n, world)
    dyn = DYNAMICS.build(backend, quad=q, num_envs=n, device="cpu")
    dyn.load_obstacles(world.geometry)
    # 12 m/s level; upside down (roll 180) at rest; descending at 4 m/s, 1.2 m up
    quat = torch.stack([quat_from_yaw(torch.tensor(0.5)), _roll(180.0), torch.tensor([1.0, 0, 0, 0])])
    dyn.reset(torch.arange(n), torch.tensor([[0.0, 0.0, 2.0], [0.0, 0.0, 2.0], [0.0, 0.0, 1.2]]), quat,
              vel=torch.tensor([[12.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -4.0]]))
    g.active[:] = True
    g.take_over(dyn.state, g.active)
    min_z = dyn.state.pos[:, 2].clone()
    for _ in range(100):  # 2 s
        dyn.step(*dyn.action_to_ctbr(g.recover(dyn.state)))
        min_z = torch.minimum(min_z, dyn.state.pos[:, 2])
    st = dyn.state
    assert st.vel.norm(dim=-1).max() < 0.3
    assert (body_z(st.quat)[:, 2] > math.cos(math.radians(5))).all()
    assert (st.pos[:, 2] - g.z_hold).abs().max() < 0.25
    assert st.pos[0, 0] < 7.0  # stopped within 7 m from 12 m/s
    # upside down: about 1.2 m lost while turning over (0.3 s of free fall and arresting it); descending: 0.7 m
    assert (min_z > 0.4).all()  # the floor contact is at 0.25 m in Columns


def test_recovery_steers_around_what_it_brakes_towards():
    g = _guard(1)
    s = _state([[0.8, -0.15, 1.5]], vel=[[6.0, 0.0, 0.0]])  # the column 1.2 m ahead, 0.15 m to the left
    g.active[:] = True
    g.take_over(s, g.active)
    a = g.desired_acceleration(s)
    assert a[0, 0] < -20.0  # brakes hard
    assert a[0, 1] < -5.0  # and pushes to the side away from the column (-y)


# ---------------------------------------------------------------------- guarded evaluation
def _dive_along_y(obs) -> torch.Tensor:
    """A bad policy: tilt 15 deg towards +y and accelerate into whatever is there (Columns: the column at the
    origin, 6 m ahead of the case start)."""
    o = obs[OBS_GROUP]
    rot = o[:, 6:15].reshape(-1, 3, 3)
    target = torch.tensor([0.0, math.sin(math.radians(15)), math.cos(math.radians(15))]).expand(len(o), 3)
    err = (rot.transpose(-1, -2) @ torch.cross(rot[:, :, 2], target, dim=-1)[:, :, None]).squeeze(-1)
    a = torch.zeros(len(o), 4)
    a[:, 0] = 2 * 0.85 * 9.81 / math.cos(math.radians(15)) / 28.0 - 1.0
    a[:, 1:3] = (8.0 * err[:, :2] / 10.0).clamp(-1, 1)
    return a


@pytest.fixture(scope="module")
def guarded_runs():
    cfg = copy.deepcopy(composed())
    cfg["env"]["start_spread"] = 0.1  # every start lines up with the column at the origin
    env = evaluation_env(cfg, 0, 6, world=shipped_world("columns"))
    out = {}
    for name in ("none", "recovery"):
        guard = build_guard(RECOVERY if name == "recovery" else None, quad_params(), env.world, 6)
        out[name] = CaseResult("columns", 0, "case0", fly_case(env, _dive_along_y, guard=guard), guard=name)
    return out


def test_unguarded_bad_policy_crashes(guarded_runs):
    s = guarded_runs["none"].summary()
    assert s["crash_count"] == 6 and s["interventions"] == 0 and not s["guarded"]


def test_guarded_run_never_ends_in_a_crash_it_could_prevent(guarded_runs):
    res = guarded_runs["recovery"]
    s = res.summary()
    assert s["guarded"] and s["interventions"] == 6 and s["intervention_reasons"] == {"contact": 6}
    assert all(f.guard_margin_m > 0 for f in res.flights)  # it took over while a stop was still possible
    assert s["crash_count"] == 0 and s["out_of_bounds_count"] == 0 and s["preventable_guarded_crashes"] == 0
    assert s["time_out_count"] == 6  # hovering when the time ran out
    assert all(f.pos[-1, 1] < -0.25 for f in res.flights)  # stopped short of the column


def test_table_has_a_guard_column_only_when_guarded(guarded_runs):
    rows = []
    for name, res in guarded_runs.items():
        rows.append({**res.summary(), "label": name, "pmm_bound_s": 0.93})
    assert "Guard interventions" not in markdown_table(rows[:1])
    table = markdown_table(rows)
    assert "Guard interventions" in table and "| 6 / 6 |" in table and "| 0 / 6 |" in table

