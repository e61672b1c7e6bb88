"""Guards: the watcher on hand-made unsafe states (tilt, low, contact, bounds with its goal exemption),
latching, the braking-room assessment, the brake-and-hover controller (over the top, whole-vector rate
saturation, the take-over line), undelayed take-over in fly_case, the crash accounting, and guarded
evaluation (interventions counted, no preventable crash; the shipped teacher on PyBullet under the hitl
and stress presets)."""

from __future__ import annotations

import copy
import math

import pytest
import torch
import yaml

from pafl.dynamics import QuadState
from pafl.env.flight_env import OBS_GROUP
from pafl.eval.evaluate import markdown_table
from pafl.eval.flights import CaseResult, Flight, evaluation_env, fly_case, next_goal
from pafl.guards import REASONS, Guard, NoGuard, build_guard
from pafl.guards.recovery import RecoveryGuard
from pafl.math3d import body_z, quat_from_yaw, quat_to_matrix
from pafl.registry import DYNAMICS, GUARDS, RegistryError
from pafl.transfer import Perturbations, TransferConfig
from pafl.worlds.world import World, geometry_from_lists
from tests.helpers import CONFIGS, composed, quad_params, shipped_world

TILT, LOW, CONTACT, BOUNDS = (1 << REASONS.index(r) for r in ("tilt", "low", "contact", "bounds"))
RECOVERY = yaml.safe_load((CONFIGS / "guard" / "recovery.yaml").read_text())
COLUMN = (2.0, 0.0)  # the one column of the test world, r = 0.1
TEACHER = CONFIGS.parent / "assets" / "demo" / "columns_teacher"  # the shipped Columns teacher


# one pytest-xdist worker runs this module (make test: --dist loadgroup), so its module fixtures run once
pytestmark = pytest.mark.xdist_group("guard_runs")


def _world(columns=((*COLUMN, 0.1, 0.0, 3.0),)) -> World:
    return World("test", geometry_from_lists([list(c) for c in columns], [], []), (-20.0, -20.0, 0.0),
                 (20.0, 20.0, 5.0), [])


def _guard(n: int, world: World | None = None) -> RecoveryGuard:
    return build_guard(RECOVERY, quad_params(), world or _world(), n)


def _state(pos, vel=None, quat=None, omega=None) -> QuadState:
    n = len(pos)
    s = QuadState.zeros(n, "cpu")
    s.motor[:] = quad_params().hover_thrust / 4  # motors at hover
    s.pos = torch.tensor(pos, dtype=torch.float32)
    if omega is not None:
        s.omega = torch.tensor(omega, dtype=torch.float32)
    if vel is not None:
        s.vel = torch.tensor(vel, dtype=torch.float32)
    if quat is not None:
        s.quat = quat
    return s


def _roll(deg: float) -> torch.Tensor:
    h = math.radians(deg) / 2
    return torch.tensor([math.cos(h), math.sin(h), 0.0, 0.0])


def _pitch(deg: float) -> torch.Tensor:
    """Thrust axis tilted ``deg`` from up towards +x."""
    h = math.radians(deg) / 2
    return torch.tensor([math.cos(h), 0.0, math.sin(h), 0.0])


A_MAX = 4 * 7.0 / 0.85  # planner drone, m/s^2
A_SIDE = math.sqrt(A_MAX**2 - 9.81**2)  # full horizontal braking with the altitude held
LAG = 1 / 20 + 2 * 0.033  # rate loop, then motors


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
    # 1.75 m to contact; stop from 10 m/s level, hovering: the loops respond (0.116 s), the thrust axis turns
    # atan(31.4 / 9.81) = 1.27 rad at 10 rad/s (2.43 m flown meanwhile), then 10^2 / (2 * 31.4) = 1.59 m
    stop = 10.0 * (LAG + math.atan2(A_SIDE, 9.81) / 10.0) + 100.0 / (2 * A_SIDE)
    assert float(g.stop_distance(unsafe)[0]) == pytest.approx(stop, rel=1e-3)
    assert float(g.margin[0]) == pytest.approx(1.75 - stop, abs=0.06)  # too late to stop: -2.3 m
    assert float(g.assess(unsafe, torch.tensor([True, False]))[0]) == pytest.approx(float(g.margin[0]))
    safe = _state([[-5.0, 5.0, 1.5], [-5.0, 5.0, 1.5]])
    _, override = g(safe, policy)
    assert override.tolist() == [True, False]  # latched: a safe state does not hand control back
    g.reset(torch.tensor([0]))
    _, override = g(safe, policy)
    assert override.tolist() == [False, False] and math.isnan(float(g.margin[0]))


def test_bounds_rule_predicts_an_exit_within_the_stopping_distance():
    g = _guard(6)
    s = _state(
        [[17.0, 10.0, 1.5],   # 10 m/s, 3 m from the +x side: needs 4.0 m to stop
         [5.0, 10.0, 1.5],    # the same 15 m away: safe (4.0 m + 0.3 s of flight = 7 m)
         [-10.0, -17.0, 1.5],  # 10 m/s towards the -y side, 3 m away
         [-10.0, 10.0, 3.7],  # climbing at 2 m/s 1.3 m below the ceiling, tilted forward: cutting the thrust stops it
         [-10.0, 10.0, 4.5],  # the same 0.5 m below it
         [-10.0, 10.0, 1.5]],  # hovering
        vel=[[10.0, 0, 0], [10.0, 0, 0], [0, -10.0, 0], [1.0, 2.0, 2.0], [1.0, 2.0, 2.0], [0, 0, 0]],
        quat=torch.stack([_pitch(65.0) if i in (3, 4) else torch.tensor([1.0, 0, 0, 0]) for i in range(6)]))
    assert g.watch(s).tolist() == [BOUNDS, 0, BOUNDS, 0, BOUNDS, 0]
    slack = g.face_slack(s)
    stop = 10.0 * (LAG + math.atan2(A_SIDE, 9.81) / 10.0) + 100.0 / (2 * A_SIDE)
    assert float(slack[0, 0]) == pytest.approx(3.0 - stop, abs=1e-3) and math.isinf(float(slack[0, 3]))
    assert float(slack[3, 2]) == pytest.approx(1.3 - (2 * 0.033 + 4 / (2 * 9.81)), abs=1e-3)  # ceiling: no turn


def test_bounds_rule_leaves_an_arrival_steering_onto_the_goal_alone():
    g = _guard(6)
    p, v = [10.0, 10.0, 1.5], [20.0, 0.0, 0.0]  # 20 m/s, 10 m before the +x side: 11 m to stop
    s = _state([p] * 6, vel=[v] * 6)
    nan = [float("nan")] * 3
    goal = torch.tensor([
        [12.5, 10.1, 1.5],   # 2.5 m ahead, 0.1 m off the line: the next step reaches it
        [12.5, 10.35, 1.5],  # 0.35 m off, 0.125 s away: 0.26 m of sideways correction still possible
        [12.5, 11.0, 1.5],   # 1 m off: a certain miss
        [9.5, 10.5, 1.5],    # passed, 0.5 m to the side: missed
        nan,                 # the next target is a waypoint: no goal to arrive at
        [25.0, 10.0, 1.5]])  # beyond the side (a goal the line only meets outside the volume)
    assert g.watch(s, goal).tolist() == [0, 0, BOUNDS, BOUNDS, BOUNDS, BOUNDS]
    assert (g.watch(s) == BOUNDS).all()  # no goal given: every predicted exit fires


def test_next_goal_only_where_the_goal_is_the_next_target():
    class _Env:
        num_envs = 2
        targets = torch.tensor([[1.0, 0.0, 1.0], [5.0, 0.0, 1.0]])  # a waypoint, then the goal
        target_idx = torch.tensor([0, 1])

        def goal(self):  # FlightEnv's per-env goal and "the goal is next" of a one-case env
            return self.targets[-1].expand(self.num_envs, 3)

        def heading_to_goal(self):
            return self.target_idx >= len(self.targets) - 1

    goal = next_goal(_Env())
    assert goal[0].isnan().all() and goal[1].tolist() == [5.0, 0.0, 1.0]


def test_braking_room_counts_the_loops_lag_a_present_rotation_and_the_fall():
    g = _guard(4)
    level = _state([[-10.0, 10.0, 1.5]] * 4, vel=[[10.0, 0, 0]] * 4,
                   quat=torch.stack([torch.tensor([1.0, 0, 0, 0])] * 2 + [_pitch(100.0)] * 2),
                   omega=[[0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 10.0, 0]])
    d = g.stop_distance(level)
    assert float(d[0]) == pytest.approx(10.0 * (LAG + math.atan2(A_SIDE, 9.81) / 10.0) + 100.0 / (2 * A_SIDE),
                                        rel=1e-3)
    # flipped forward 100 deg: the axis turns 100 + 73 deg to full braking, and falls on the way
    assert float(d[2]) > float(d[0]) + 10.0 * math.radians(100.0) / 10.0
    t, z, vz = g.until_upright(level)
    assert float(t[0]) == pytest.approx(LAG, abs=1e-6) and float(z[0]) == pytest.approx(1.5, abs=1e-5)
    assert float(vz[0]) == pytest.approx(0.0, abs=1e-5)  # hovering and upright: no fall
    assert float(t[2]) == pytest.approx(LAG + math.radians(100.0) / 10.0, rel=1e-3)
    # the hover thrust pointing 10 deg below the horizontal, then a short free fall, then lift on the way up
    assert float(vz[2]) < -0.05 and float(z[2]) < 1.4
    # still pitching forward at 10 rad/s: 1 / rate_gain + motor_tau = 0.083 s more of it (0.83 rad) before the
    # loops have reversed it, so later upright, lower and faster down, and a longer stop
    assert float(t[3] - t[2]) == pytest.approx(0.083, abs=2e-3)
    assert float(z[3]) < float(z[2]) and float(vz[3]) < float(vz[2]) and float(d[3]) > float(d[2])
    low = _state([[-10.0, 10.0, 0.6]], vel=[[10.0, 0, -3.0]])  # 0.1 m above min_height, falling at 3 m/s
    assert math.isinf(float(_guard(1).stop_distance(low)[0]))  # the floor cannot be avoided


def test_recover_saturates_the_rate_vector_as_a_whole():
    g = _guard(1)
    s = _state([[-10.0, 10.0, 1.5]], vel=[[0.0, 0.0, 0.0]],
               quat=torch.nn.functional.normalize(torch.tensor([[0.5, 0.6, 0.3, 0.0]]), dim=-1))
    g.active[:] = True
    g.take_over(s, g.active)
    rates = g.recover(s)[0, 1:3]
    assert float(rates.abs().max()) == pytest.approx(1.0)  # saturated...
    rot = quat_to_matrix(s.quat)[0]
    axis = torch.cross(rot[:, 2], torch.tensor([0.0, 0.0, 1.0]), dim=0)
    want = (rot.T @ axis)[:2]
    assert float(torch.nn.functional.cosine_similarity(rates, want, dim=0)) > 0.999  # ...along the error


def test_recovery_swings_a_forward_flip_back_over_the_top():
    q = quad_params()
    world = _world(columns=())
    g = _guard(1, world)
    dyn = DYNAMICS.build("analytic", quad=q, num_envs=1, device="cpu")
    yaw = quat_from_yaw(torch.tensor(0.3))  # flying along x rotated by 0.3 rad
    flip = torch.tensor([math.cos(math.radians(55)), 0.0, math.sin(math.radians(55)), 0.0])  # 110 deg forward
    from pafl.math3d import quat_mul

    v = torch.tensor([[11.0 * math.cos(0.3), 11.0 * math.sin(0.3), 0.0]])
    dyn.reset(torch.arange(1), torch.tensor([[0.0, 0.0, 2.0]]), quat_mul(yaw[None], flip[None]), vel=v)
    g.active[:] = True
    g.take_over(dyn.state, g.active)
    side = torch.tensor([-math.sin(0.3), math.cos(0.3), 0.0])
    worst = 0.0
    for _ in range(25):  # 0.5 s: over the top and braking
        dyn.step(*dyn.action_to_ctbr(g.recover(dyn.state)))
        worst = max(worst, abs(float(body_z(dyn.state.quat)[0] @ side)))
    assert worst < 0.1  # the thrust axis stays in the vertical plane of the flight: nothing pushes sideways
    assert float(body_z(dyn.state.quat)[0, 2]) > 0.4 and float(dyn.state.vel[0] @ v[0]) < 11.0**2


def _judge_flip_state() -> QuadState:
    """The hitl take-over that crashed with braking room to spare before the fix (Columns case 0, run 9):
    flipped 104 deg forward at 11 m/s, still rotating, the column at (-1.24, 3.25) 6.3 m ahead and 0.5 m to
    the side of the straight line."""
    s = _state([[-0.9341, -2.9889, 1.7878]], vel=[[-1.45, 11.086, 0.052]], omega=[[-5.89, 4.32, -1.38]],
               quat=torch.tensor([[0.4901, -0.3637, 0.7015, 0.368]]))
    return s


@pytest.mark.parametrize("backend", ["analytic", pytest.param("pybullet", marks=pytest.mark.pybullet)])
def test_recovery_saves_the_take_over_it_had_room_for(backend):
    if backend == "pybullet":
        pytest.importorskip("pybullet")
    world = shipped_world("columns")
    flown = quad_params(mass=1.1 * 0.85)  # the hitl vehicle
    g = _guard(1, world)
    start = _judge_flip_state()
    assert float(_guard(1, world).__class__(flown, world, 1).assess(start)[0]) > 0  # room to spare on the flown one
    dyn = DYNAMICS.build(backend, quad=flown, num_envs=1, device="cpu")
    dyn.load_obstacles(world.geometry)
    dyn.reset(torch.arange(1), start.pos, start.quat, vel=start.vel, omega=start.omega)
    g.active[:] = True
    g.take_over(dyn.state, g.active)
    line, heading = start.pos[0, :2], torch.nn.functional.normalize(start.vel[0, :2], dim=0)
    clear, across = float("inf"), 0.0
    for _ in range(100):  # 2 s
        dyn.step(*dyn.action_to_ctbr(g.recover(dyn.state)))
        clear = min(clear, float(world.geometry.sdf(dyn.state.pos)[0]))
        e = dyn.state.pos[0, :2] - line
        across = max(across, abs(float(e[0] * heading[1] - e[1] * heading[0])))
    assert clear > 0.15 and float(dyn.state.vel.norm()) < 0.3  # stopped without touching anything
    assert across < 0.15  # on the straight line whose room was measured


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
    # at 5.5 m/s the contact rule's 0.3 s look-ahead is about the braking distance: it takes over at the limit
    # (room -0.1..0 m), and braking with the sideways dodge still stops short
    assert all(abs(f.guard_margin_m) < 0.25 for f in res.flights)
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



# ---------------------------------------------------------------------- take-over in fly_case and accounting
class _GuardFromStep(Guard):
    """Takes every env over from the ``at``-th step on and flies a constant command."""

    def __init__(self, *args, at: int, command: float, **kw):
        super().__init__(*args, **kw)
        self.at, self.command, self.calls = at, command, 0

    def watch(self, state, goal=None):
        self.calls += 1
        return torch.full((self.num_envs,), int(self.calls >= self.at), dtype=torch.long)

    def recover(self, state):
        return torch.full((self.num_envs, 4), self.command)


def test_fly_case_hands_the_vehicle_to_the_guard_undelayed():
    """Under a 40 ms action delay the policy's actions reach the vehicle two steps late; from the take-over on
    only the guard's commands do, at once: none of the policy's still in the delay line."""
    env = evaluation_env(copy.deepcopy(composed()), 0, 2)
    applied, step = [], env.step

    def recording_step(action):
        applied.append(float(action[0, 0]))
        return step(action)

    env.step = recording_step
    k = iter(range(10_000))
    policy = lambda obs: torch.full((2, 4), 0.01 * next(k))  # noqa: E731  (action k at step k)
    delay = Perturbations(TransferConfig(action_delay_s=0.04), 2, env.dt, env.dyn.hover_action(2), torch.Generator())
    guard = _GuardFromStep(quad_params(), env.world, 2, at=6, command=-0.25)
    flights = fly_case(env, policy, transfer=delay, guard=guard)
    hover = float(env.dyn.hover_action(1)[0, 0])
    assert applied[:2] == pytest.approx([hover, hover])
    assert applied[2:5] == pytest.approx([0.0, 0.01, 0.02])  # the policy's, two steps late
    assert applied[5:] == pytest.approx([-0.25] * len(applied[5:]))  # from the 6th step: the guard's
    assert all(f.guard_reasons == ("tilt",) for f in flights)


def _flight(outcome: str, reasons=(), margin=None) -> Flight:
    z = torch.zeros(1, 3)
    return Flight(outcome == "success", outcome, 1.0, z, z, guard_reasons=reasons, guard_margin_m=margin)


def test_preventable_crashes_count_unflagged_ones_and_those_with_room():
    flights = [_flight("crash"),  # never flagged: the guard let it crash
               _flight("out_of_bounds"),  # never flagged exit
               _flight("crash", ("tilt",), 0.8),  # braking room to spare, crashed anyway
               _flight("crash", ("contact",), -1.5),  # too late to stop
               _flight("out_of_bounds", ("bounds",), -7.0),  # a certain miss at 22 m/s, 2.5 m before the side
               _flight("time_out", ("tilt",), 1.0),  # saved
               _flight("success")]
    s = CaseResult("columns", 0, "case0", flights, guard="recovery").summary()
    assert (s["interventions"], s["guarded_crashes"], s["unflagged_crashes"]) == (4, 3, 2)
    assert s["preventable_guarded_crashes"] == 3 and s["intervention_reasons"] == {"bounds": 1, "contact": 1,
                                                                                   "tilt": 2}
    s = CaseResult("columns", 0, "case0", flights[:2], guard="none").summary()
    assert (s["unflagged_crashes"], s["preventable_guarded_crashes"]) == (0, 0)  # no guard watched


# ---------------------------------------------------------------------- the shipped teacher on PyBullet
@pytest.fixture(scope="module")
def teacher_runs(tmp_path_factory):
    """The shipped Columns teacher, 20 runs of case 0, with the recovery guard: PyBullet under the hitl and
    stress presets, and clean on both backends (what ``pafl-eval assets/demo/columns_teacher --preset ...`` flies)."""
    pytest.importorskip("pybullet")
    from pafl.cli.common import load_run_config
    from pafl.cli.evaluate import apply_presets
    from pafl.eval.evaluate import evaluate

    out = {}
    for name, presets in {"hitl": ["dynamics=pybullet", "transfer=hitl"],
                          "stress": ["dynamics=pybullet", "transfer=stress"],
                          "clean_pybullet": ["dynamics=pybullet"], "clean_analytic": []}.items():
        cfg = apply_presets(load_run_config(TEACHER), [*presets, "guard=recovery"])
        cfg["eval"] = {**cfg.get("eval", {}), "plots": False, "runs_per_case": 20}
        out[name] = evaluate(cfg, TEACHER / "model_500.pt", tmp_path_factory.mktemp(name), progress=False)[0]
    return out


@pytest.mark.pybullet  # the four evaluations take about 10 s here
@pytest.mark.parametrize("preset", ["hitl", "stress"])
def test_teacher_on_pybullet_never_crashes_where_the_guard_could_have_prevented_it(teacher_runs, preset):
    s = teacher_runs[preset]
    assert s["guarded"] and s["runs"] == 20 and s["interventions"] >= 15  # the delay breaks this teacher
    assert s["unflagged_crashes"] == 0 and s["preventable_guarded_crashes"] == 0


@pytest.mark.pybullet
@pytest.mark.parametrize("backend", ["clean_analytic", "clean_pybullet"])
def test_guard_leaves_clean_teacher_flights_alone(teacher_runs, backend):
    s = teacher_runs[backend]
    assert s["interventions"] == 0 and s["success_rate"] == 1.0
