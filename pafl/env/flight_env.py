"""FlightEnv: a batched minimum-time flight task behind rsl-rl's :class:`VecEnv`.

One env instance flies ``num_envs`` vehicles on one world, on one case or on several (``env.cases``): then
every env draws its case at each reset (a registered case sampler, :mod:`pafl.curricula.cases`) and follows
that case's guiding path, γ(t), waypoints and gates; observations keep their shape, so one policy flies
every case. Each control step: actions are
checked for NaN/inf, with probability ``action_repeat_prob`` replaced by the env's previous applied
action (delay randomisation for training), mapped to CTBR and applied by the dynamics backend;
progress s(p) is measured on the guiding path, the next target (waypoint, then goal) is reached when
the swept segment of the step comes within ``waypoint_radius`` of it, or, for a waypoint standing in
a gate, crosses the gate's plane inside its opening (:mod:`pafl.worlds.gates`); contact is the
swept segment coming within ``clearance`` of an obstacle; γ(t) is updated; the composer computes
the reward. Episodes end on contact, leaving the bounds, missing a waypoint (progress more than
``miss_margin`` m of path past it, unreached), reaching the goal after every waypoint, or the time
limit (reported as ``time_outs``). Finished envs reset inside :meth:`step`; envs whose state turns
non-finite are reset too and counted, so NaN never reaches the learner.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Protocol

import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from pafl.curricula import CaseSampler, Curriculum, UniformCases
from pafl.dynamics import Dynamics
from pafl.dynamics.base import Dynamics as _BaseDynamics
from pafl.env.actions import BodyRates
from pafl.env.observations import ObsState
from pafl.math3d import quat_from_yaw, quat_to_matrix, yaw_of
from pafl.path import GuidingPath
from pafl.path.guide import GammaConfig
from pafl.registry import ACTIONS, OBSERVATIONS
from pafl.rewards import RewardComposer, RewardState
from pafl.schema import INDEX, NONNEG, POS, UNIT, Rule, check_fields, optional, ranged
from pafl.worlds import World
from pafl.worlds.bank import bank_of, doorway_via
from pafl.worlds.gates import Openings

OBS_GROUP = "teacher"


class Sensor(Protocol):
    """What the env needs of a sensor (e.g. :class:`pafl.sensors.depth.DepthCamera`)."""

    def render(self, pos: torch.Tensor, quat: torch.Tensor) -> torch.Tensor:
        """``(N, 3)`` positions, ``(N, 4)`` quaternions -> ``(N, H, W)`` images."""


@dataclass
class EnvConfig:
    """Task parameters (SI units).

    Attributes:
        num_envs: vehicles flown in parallel.
        case: index of the world's start/goal case (the single-case form).
        cases: None (fly ``case``), ``"all"`` or a list of case indices: each reset draws one of them.
        case_sampler: how a multi-case env draws a case per reset: ``{"name": <registered>, **params}``.
        start_spread: starts are drawn uniformly in a cube of this half-width around the case start.
        clearance: contact distance from an obstacle surface (m).
        episode_time_s: time limit; None takes the world's.
        seed: seed of the env's generator (starts, curriculum draws, action repeats).
        gamma: parameters of γ(t).
        action_repeat_prob: per env and step, the probability that the vehicle applies the previous applied
            action instead of the new one (one-step delay randomisation, FlightBench's "50 % chance the previous
            action is applied"); 0 never repeats and draws nothing.
        miss_margin: a waypoint counts as missed, and the episode ends, once progress s(p) lies this many
            metres of guiding path beyond it while it is unreached; None never ends an episode so (the
            vehicle may turn back for it). The goal is never missed: s(p) ends there.
        obs_frame: the frame of the teacher's observation: ``world``; ``body`` (velocity and the relative
            vectors rotated by R(q)ᵀ; p and R(q) stay in the world frame); or ``case``: the frame of the env's
            case start (origin at the case start, x along its start yaw, z up), for p, R(q), velocity and the
            relative vectors alike. In the case frame every straight case begins as the same task ("the goal
            lies ahead along x"), so one policy flies all cases of a world alike instead of learning each.
            ``case_rel``: as ``case`` but p stays in the world frame, so the policy can still tell where in the
            map it is (the teacher knows the obstacles only through p and the guiding path).
        observation: the teacher's observation set, ``{"name": <registered>, **params}``
            (:mod:`pafl.env.observations`): ``state`` (the 35 above, in ``obs_frame``) or ``perceive`` (no world
            position; body-frame path vectors and a ring of ranges to the obstacles).
        action: how the policy's body rates reach the vehicle, ``{"name": <registered>, **params}``
            (:mod:`pafl.env.actions`): ``ctbr`` (as commanded) or ``yaw_to_velocity`` (yaw hard-wired to the
            direction of flight).
    """

    num_envs: int = 1024
    case: int = ranged(0, INDEX)
    cases: str | list[int] | None = None
    case_sampler: dict = field(default_factory=lambda: {"name": "uniform"})
    start_spread: float = ranged(0.25, NONNEG)
    clearance: float = ranged(0.15, NONNEG)
    episode_time_s: float | None = ranged(None, optional(POS))
    seed: int = 0
    gamma: GammaConfig = field(default_factory=GammaConfig)
    action_repeat_prob: float = ranged(0.0, UNIT)
    miss_margin: float | None = ranged(1.0, optional(POS))
    obs_frame: str = ranged("world", Rule("enum", choices=("world", "body", "case", "case_rel")))
    observation: dict = field(default_factory=lambda: {"name": "state"})
    action: dict = field(default_factory=lambda: {"name": "ctbr"})

    def __post_init__(self) -> None:
        check_fields(self, "env")  # the fields' own rules, as validation reads them

    def to_dict(self) -> dict:
        return asdict(self)


class FlightEnv(VecEnv):
    """Batched flight env.

    Args:
        world: obstacles, bounds and cases. path: the case's guiding path (same device).
        dynamics: a backend with ``num_envs`` envs. rewards: the composer. curriculum: start-state strategy.
        cfg: task parameters.
    """

    num_obs = 35  # the default observation set's; an instance takes its set's (self.observation.num_obs)

    def __init__(self, world: World, path: GuidingPath, dynamics: Dynamics, rewards: RewardComposer,
                 curriculum: Curriculum, cfg: EnvConfig, sensor: Sensor | None = None,
                 cases: list[int] | None = None, case_sampler: CaseSampler | None = None):
        self.world, self.path, self.dyn, self.rewards, self.curriculum = world, path, dynamics, rewards, curriculum
        self.sensor = sensor
        self.cfg = cfg
        self.num_envs = cfg.num_envs
        self.num_actions = 4
        self.device = dynamics.device
        self.dt = dynamics.dt
        self.cases = list(cases) if cases is not None else [cfg.case]  # world case index per slot
        if path.num_cases != len(self.cases):
            raise ValueError(f"{path.num_cases} guiding paths for {len(self.cases)} cases {self.cases}")
        self.case = world.case(self.cases[0])
        self.multi_case = len(self.cases) > 1
        self.case_sampler = case_sampler or UniformCases()
        self.case_sampler.setup(len(self.cases), dynamics.device)
        t_ep = cfg.episode_time_s or world.episode_time_s
        self.max_episode_length = int(round(t_ep / self.dt))
        dev, n = self.device, self.num_envs
        self.generator = torch.Generator(device=dev).manual_seed(cfg.seed)
        self._set_targets(world, path)
        curriculum.setup(self.num_groups)
        self.slot = torch.zeros(n, dtype=torch.long, device=dev)  # each env's case slot (index into self.cases)
        self.episode_length_buf = torch.zeros(n, dtype=torch.long, device=dev)
        self.target_idx = torch.zeros(n, dtype=torch.long, device=dev)
        self.s = torch.zeros(n, device=dev)
        self.gamma_s = torch.zeros(n, device=dev)
        self.last_action = torch.zeros(n, 4, device=dev)
        self.from_case_start = torch.ones(n, dtype=torch.bool, device=dev)
        self.nonfinite_resets = 0
        self.terminal_pos = torch.zeros(n, 3, device=dev)  # where each env's last episode ended
        self.keep_final_obs = False  # True: extras["final_obs"] holds the last teacher obs of the envs that ended
        self._sdf_pos = torch.zeros(n, device=dev)  # clearance of the current positions
        self.observation = OBSERVATIONS.build_section(cfg.observation, "env.observation", geometry=world.geometry,
                                                      frame=cfg.obs_frame)
        self.num_obs = int(self.observation.num_obs)
        self.action_map = ACTIONS.build_section(cfg.action, "env.action", omega_max=dynamics.quad.omega_max)
        self._map_rates = not isinstance(self.action_map, BodyRates)
        if world.geometry.num_layouts > 1 and type(dynamics).load_obstacles is not _BaseDynamics.load_obstacles:
            raise ValueError(f"world '{world.name}' draws a layout per env; dynamics '{type(dynamics).__name__}' "
                             "has its own collision engine, which holds one layout (use dynamics=analytic)")
        dynamics.load_obstacles(world.geometry)  # a backend with a collision engine (pybullet) builds them
        self.reset_envs(torch.arange(n, device=dev))

    # ------------------------------------------------------------------ VecEnv API
    def get_observations(self) -> TensorDict:
        route = self._path_here()  # one path search serves both groups
        groups = {OBS_GROUP: self._teacher_obs(route)}
        if self.sensor is not None:  # vision runs only: a teacher run carries no images
            groups.update(self._sensor_obs(route))
        return TensorDict(groups, batch_size=[self.num_envs], device=self.device)

    def attach_sensor(self, sensor: Sensor) -> None:
        """From now on, observations add the groups ``"depth"`` and ``"student"`` (see :meth:`_sensor_obs`)."""
        self.sensor = sensor

    def reset(self) -> tuple[TensorDict, dict]:
        self.reset_envs(torch.arange(self.num_envs, device=self.device))
        return self.get_observations(), {}

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        n, dev = self.num_envs, self.device
        st = self.dyn.state
        bad_action = ~torch.isfinite(actions).all(-1)
        actions = torch.where(bad_action[:, None], self.dyn.hover_action(n), actions).clamp(-1.0, 1.0)
        if self.cfg.action_repeat_prob > 0.0:  # delay randomisation: some envs apply their previous action
            repeat = torch.rand(n, generator=self.generator, device=dev) < self.cfg.action_repeat_prob
            actions = torch.where(repeat[:, None], self.last_action, actions)
        p_prev = st.pos.clone()
        thrust, rates = self.dyn.action_to_ctbr(actions)
        if self._map_rates:  # env.action: e.g. the yaw hard-wired to the direction of flight
            rates = self.action_map(rates, quat_to_matrix(st.quat), st.vel)
        self.dyn.step(thrust, rates)
        st = self.dyn.state
        bad = bad_action | ~(torch.isfinite(st.pos).all(-1) & torch.isfinite(st.vel).all(-1)
                             & torch.isfinite(st.quat).all(-1) & torch.isfinite(st.omega).all(-1))
        if bad.any():  # keep non-finite numbers away from everything downstream
            for t in (st.pos, st.vel, st.omega):
                t[bad] = 0.0
            st.pos[bad] = p_prev[bad].nan_to_num(0.0)
            st.quat[bad] = torch.tensor([1.0, 0.0, 0.0, 0.0], device=dev)
        p = st.pos
        self.episode_length_buf += 1
        prev_action, self.last_action = self.last_action, actions

        s_prev = self.s
        case = self.case_arg
        self.s, path_dist = self.path.project(p, s_prev, case=case)
        n_targets = self._n_targets[self.slot]  # (N,) per env's case
        reached, offset = self.openings.reached(p_prev, p, self._target_flat_idx())
        radius = self.world.waypoint_radius
        wp_reward = torch.where(reached, torch.exp(-offset / radius), torch.zeros_like(offset))
        self.target_idx = self.target_idx + reached.long()
        success = self.target_idx >= n_targets
        missed = torch.zeros_like(success)
        if self.cfg.miss_margin is not None and self._any_waypoints:  # only waypoints can be missed
            passed_s = self._target_s_flat[self._target_flat_idx()] + self.cfg.miss_margin
            missed = (self.target_idx < n_targets - 1) & (self.s > passed_s)
        out = ~self.world.inside_bounds(p)
        crashed = self._swept_contact(p_prev, p) | out
        engine_contact = self.dyn.contacts()  # None unless the backend has its own collision engine
        if engine_contact is not None:
            crashed |= engine_contact
        crashed &= ~success
        missed &= ~crashed & ~success
        self.gamma_s, gamma = self.path.gamma_step(p, self.s, self.gamma_s, self.world.geometry, self.cfg.gamma,
                                                   case=case, layout=self.layout)
        d = gamma - p
        rs = RewardState(progress=self.s - s_prev, s=self.s, path_dist=path_dist,
                         path_length=self._path_length(), waypoint=wp_reward,
                         collided=crashed.float(),
                         success=success.float(),
                         omega=st.omega, yaw=yaw_of(st.quat), dir_yaw=torch.atan2(d[:, 1], d[:, 0]), dt=self.dt,
                         pos=p, vel=st.vel, quat=st.quat, action=actions, prev_action=prev_action,
                         obstacle_dist=self._sdf_pos, step=self.episode_length_buf, case=self.case_index,
                         missed=missed.float())
        reward = self.rewards(rs)
        reward = torch.where(bad, torch.zeros_like(reward), reward)
        time_out = (self.episode_length_buf >= self.max_episode_length) & ~success & ~crashed & ~missed
        dones = success | crashed | missed | time_out | bad
        extras: dict = {"time_outs": time_out | bad}
        if dones.any():
            ids = dones.nonzero(as_tuple=False).squeeze(-1)
            self.nonfinite_resets += int(bad.sum())
            extras["episode"] = self._episode_stats(ids, success, crashed, out, missed, time_out)
            self.terminal_pos[ids] = p[ids]
            if self.keep_final_obs:  # the Gymnasium view's final_obs (pafl.env.gym_env): (M, 35), before the reset
                extras["final_obs"] = self._teacher_obs()[ids]
            self.reset_envs(ids)
        return self.get_observations(), reward, dones.float(), extras

    # ------------------------------------------------------------------ cases
    @property
    def case_arg(self) -> torch.Tensor | None:
        """What path queries take as ``case``: each env's slot in a multi-case env, None in a single-case one."""
        return self.slot if self.multi_case else None

    @property
    def layout(self) -> torch.Tensor | None:
        """``(N,)`` long: each env's layout in a bank of drawn layouts; None on a map file (one layout)."""
        return None if self._slot_layout is None else self._slot_layout[self.slot]

    @property
    def group(self) -> torch.Tensor:
        """``(N,)`` long: each env's curriculum group (its case slot on a map file; its case's index within its
        layout in a bank, so that curricula and statistics pool the layouts)."""
        return self._slot_group[self.slot]

    @property
    def case_index(self) -> torch.Tensor:
        """``(N,)`` long: the world case index each env flies."""
        return self._case_ids[self.slot]

    def _set_targets(self, world: World, path: GuidingPath) -> None:
        """Every case's targets in one flat table (gate openings included), indexed per env by slot."""
        dev = self.device
        cases = [world.case(c) for c in self.cases]
        flat = [t for c in cases for t in c.targets]
        gates = [g for c in cases for g in c.target_gates]
        counts = [len(c.targets) for c in cases]
        self._case_ids = torch.tensor(self.cases, device=dev)
        self._n_targets = torch.tensor(counts, device=dev)
        self._target_off = torch.tensor([sum(counts[:i]) for i in range(len(counts))], device=dev)
        self._any_waypoints = max(counts) > 1
        self._targets_flat = torch.tensor(flat, device=dev)  # (sum T, 3)
        self.openings = Openings(self._targets_flat, gates, world.waypoint_radius)
        ts = [p.target_s.to(dev) for p in path.paths]
        self._target_s_flat = torch.cat(ts)
        pad = torch.full((len(ts), max(counts)), float("inf"), device=dev)
        for i, t in enumerate(ts):
            pad[i, : len(t)] = t
        self._target_s_pad = pad  # (C, T_max), inf past a case's last target
        self.targets = torch.tensor(self.case.targets, device=dev)  # the first case's (T, 3), for one-case callers
        self.target_s = ts[0]
        # a bank of drawn layouts (pafl.worlds.bank): each slot's layout, and the group its curriculum and per-case
        # statistics pool it in (the case's index within its layout); a map file: one layout, a group per slot
        bank = bank_of(world)
        self._slot_layout = None if bank is None else torch.as_tensor(bank.case_layout, device=dev)[self._case_ids]
        self._slot_group = (torch.arange(len(cases), device=dev) if bank is None
                            else torch.as_tensor(bank.case_group, device=dev)[self._case_ids])
        self.num_groups = int(self._slot_group.max()) + 1
        self._starts = torch.tensor([c.start for c in cases], device=dev)
        self._start_yaws = torch.tensor([c.start_yaw for c in cases], device=dev)
        self._case_frames = quat_to_matrix(quat_from_yaw(self._start_yaws))  # (C, 3, 3) case start frame -> world
        self._set_route(bank, path)

    def _set_route(self, bank, path: GuidingPath) -> None:
        """What a navigation stack tells a student of a drawn world with rooms (:meth:`next_route`): each case's
        doorway centres in the order its guiding path passes them, then the goal, with their arc lengths along the
        path. None elsewhere: there the next target is the route (waypoints, gates, the goal)."""
        self._route = None
        if bank is None:
            return
        routes = [doorway_via(bank.layouts[bank.case_layout[c]], bank.cases[c]) for c in self.cases]
        if not any(routes):
            return
        dev, k = self.device, 1 + max(len(r) for r in routes)
        pts = torch.zeros(len(routes), k, 3, device=dev)
        arc = torch.full((len(routes), k), float("inf"), device=dev)
        for i, (via, case_path) in enumerate(zip(routes, path.paths)):
            if via:
                v = torch.tensor(via, dtype=torch.float32, device=dev)
                pts[i, : len(via)] = v
                arc[i, : len(via)] = case_path.project(v)[0]
            pts[i, len(via)] = self._targets_flat[self._target_off[i] + self._n_targets[i] - 1]  # the goal
        self._route, self._route_s, self._n_route = pts, arc, torch.tensor([len(r) + 1 for r in routes], device=dev)

    def next_route(self) -> torch.Tensor:
        """``(N, 3)`` the next point a navigation stack gives each env's vehicle: on a drawn world with rooms the
        next doorway its guiding path passes (the goal once the last is behind it: progress s(p) beyond it), else
        :meth:`next_target`."""
        if self._route is None:
            return self.next_target()
        passed = (self._route_s[self.slot] <= self.s[:, None]).sum(-1)
        idx = torch.minimum(passed, self._n_route[self.slot] - 1)
        return self._route[self.slot, idx]

    def _target_flat_idx(self) -> torch.Tensor:
        """``(N,)`` row of each env's next target in the flat target table (the goal once all are passed)."""
        return self._target_off[self.slot] + torch.minimum(self.target_idx, self._n_targets[self.slot] - 1)

    def next_target(self) -> torch.Tensor:
        """``(N, 3)`` each env's next target (its goal once every waypoint is passed)."""
        return self._targets_flat[self._target_flat_idx()]

    def goal(self) -> torch.Tensor:
        """``(N, 3)`` each env's goal."""
        return self._targets_flat[self._target_off[self.slot] + self._n_targets[self.slot] - 1]

    def heading_to_goal(self) -> torch.Tensor:
        """``(N,)`` bool: every waypoint passed, the goal is next."""
        return self.target_idx >= self._n_targets[self.slot] - 1

    def _path_length(self) -> float | torch.Tensor:
        """The guiding path's length: a float for one case, ``(N,)`` m per env for several."""
        return self.path.length_of(self.slot, self.num_envs) if self.multi_case else self.path.length

    # ------------------------------------------------------------------ internals
    def reset_envs(self, ids: torch.Tensor) -> None:
        """Reset ``ids``: draw each one's case (multi-case), then start around the case start, or along the
        path where the curriculum says."""
        m, dev, g = len(ids), self.device, self.generator
        spread = self.cfg.start_spread
        if self.multi_case:  # a single-case env draws nothing here, so its random stream is unchanged
            self.slot[ids] = self.case_sampler.sample(m, g, dev)
        slot = self.slot[ids]
        case = slot if self.multi_case else None
        pos = self._starts[slot] + (torch.rand(m, 3, generator=g, device=dev) * 2 - 1) * spread
        yaw = self._start_yaws[slot].clone()
        # one case: the interface's original three arguments (a plugin curriculum may not take the slot)
        group = self._slot_group[slot]
        along, frac = self.curriculum.along_path(m, g, dev, group) if self.multi_case else \
            self.curriculum.along_path(m, g, dev)
        length = self.path.length_of(case, m)
        layout = None if self._slot_layout is None else self._slot_layout[slot]
        s0 = torch.zeros(m, device=dev)
        vel = None
        if along.any():
            s_along = frac[along] * length[along]
            c_along = case[along] if case is not None else None
            p_along, tan = self.path.point_and_tangent_at(s_along, c_along)
            clear = self._path_start_clear(p_along, layout[along] if layout is not None else None)
            if clear is not None:  # a path start too near an obstacle starts from its case start instead
                along[along.nonzero().squeeze(-1)[~clear]] = False
                p_along, tan, s_along = p_along[clear], tan[clear], s_along[clear]
            pos[along] = p_along
            yaw[along] = torch.atan2(tan[:, 1], tan[:, 0])
            s0[along] = s_along
            speed = self._along_path_speed(int(along.sum()), group[along])
            if speed is not None:
                vel = torch.zeros(m, 3, device=dev)
                vel[along] = tan * speed[:, None]
        s0, _ = self.path.project(pos, s0, case=case)
        self.dyn.reset(ids, pos, quat_from_yaw(yaw), vel)
        self._sdf_pos[ids] = self.world.geometry.sdf(pos, layout=layout)
        self.s[ids] = s0
        self.gamma_s[ids] = torch.minimum(s0 + self.cfg.gamma.start, length)
        self.target_idx[ids] = torch.searchsorted(self._target_s_pad[slot], s0[:, None].contiguous(),
                                                  right=True).squeeze(-1)
        self.episode_length_buf[ids] = 0
        self.last_action[ids] = self.dyn.hover_action(m)
        self.from_case_start[ids] = ~along

    def _path_start_clear(self, points: torch.Tensor, layout: torch.Tensor | None) -> torch.Tensor | None:
        """``(K,)`` bool: the path start points at least the curriculum's ``clearance`` m from every obstacle, or
        None where the curriculum asks for none (0, the default, or a plugin without the attribute: nothing is
        computed, so the run's numbers are those of the code before the check). Why: a guiding path that keeps
        clear of the structure only (``world.route_around=structure``) crosses obstacles, and a start inside one
        is a crash the policy cannot avoid."""
        clearance = float(getattr(self.curriculum, "clearance", 0.0))
        if clearance <= 0.0:
            return None
        return self.world.geometry.sdf(points, layout=layout) >= clearance

    def _along_path_speed(self, n: int, slot: torch.Tensor) -> torch.Tensor | None:
        """The curriculum's speeds for ``n`` path starts, or None (at hover; also for a plugin curriculum
        written before :meth:`~pafl.curricula.strategies.Curriculum.along_path_speed` existed)."""
        fn = getattr(self.curriculum, "along_path_speed", None)
        if fn is None:
            return None
        return fn(n, self.generator, self.device, slot) if self.multi_case else fn(n, self.generator, self.device)

    def _swept_contact(self, a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
        """Contact along the step's segment; exact tests only where the endpoint SDFs cannot rule it out.

        Every point of a→b lies within |b - a| / 2 of an endpoint, and the SDF is 1-Lipschitz, so
        ``min(sdf(a), sdf(b)) - |b - a| / 2 >= clearance`` proves the segment clear.
        """
        c = self.cfg.clearance
        geo = self.world.geometry
        layout = self.layout
        sdf_b = geo.sdf(b, layout=layout)
        d = torch.minimum(self._sdf_pos, sdf_b) - 0.5 * (b - a).norm(dim=-1)  # _sdf_pos = sdf(a)
        self._sdf_pos = sdf_b
        hit = sdf_b < c
        unsure = (d < c) & ~hit
        if unsure.any():
            hit[unsure] = ~geo.segment_clear(a[unsure], b[unsure], c, layout=None if layout is None else layout[unsure])
        return hit

    def _teacher_obs(self, route: tuple[torch.Tensor, ...] | None = None) -> torch.Tensor:
        """``(N, num_obs)``: the observation set's (``env.observation``, :mod:`pafl.env.observations`); the default
        ``state`` set is ``(N, 35)``: p, v, R(q) (9), omega, last action (4), next target - p, γ - p, path point
        - p, path tangent at s, progress fraction, in ``env.obs_frame``; SI units."""
        st = self.dyn.state
        p = st.pos
        gamma, on_path, tangent, progress = self._path_here() if route is None else route
        rel = torch.stack((self.next_target() - p, gamma - p, on_path - p, tangent), dim=1)  # (N, 4, 3)
        return self.observation(ObsState(
            pos=p, vel=st.vel, quat=st.quat, rot=quat_to_matrix(st.quat), omega=st.omega,
            last_action=self.last_action, rel=rel, progress=progress,
            case_frame=self._case_frames[self.slot], case_start=self._starts[self.slot], layout=self.layout))

    def _path_here(self) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """The guiding path where each vehicle is: γ(t), the path point at its progress s, the tangent there
        ``(N, 3)`` each (world frame) and the progress fraction s / length ``(N, 1)``."""
        pts, tan = self.path.point_and_tangent_at(torch.stack((self.gamma_s, self.s), 1), self.case_arg)  # (N, 2, 3)
        return pts[:, 0], pts[:, 1], tan[:, 1], (self.s / self._path_length())[:, None]

    def _sensor_obs(self, route: tuple[torch.Tensor, ...]) -> dict[str, torch.Tensor]:
        """``"depth"`` ``(N, 1, H, W)`` z-depth (m) of the sensor; ``"student"`` ``(N, 32)``: what a vehicle
        knows without a map: v (world frame, m/s), R(q) row-major, omega (body frame, rad/s), last action, and
        what a navigation stack gives it: the next waypoint/gate (the goal once all are passed) relative to the
        vehicle, world frame, m (in drawn rooms the next doorway, :meth:`next_route`); then the route (10): γ - p,
        path point - p, tangent (world frame) and progress fraction of the guiding path. A student may select
        the route only where that path is a floor plan's (``world.route_around=structure``, checked by the vision
        pipeline): elsewhere it was planned around the obstacles and would tell them."""
        st = self.dyn.state
        # a bank's vehicles each see their own layout (a sensor of one map is called as it always was)
        frames = (self.sensor.render(st.pos, st.quat) if self._slot_layout is None
                  else self.sensor.render(st.pos, st.quat, layout=self.layout))
        depth = torch.as_tensor(frames, device=self.device, dtype=torch.float32)
        gamma, on_path, tangent, progress = route  # :meth:`_path_here`, shared with the teacher's group
        own = torch.cat((st.vel, quat_to_matrix(st.quat).reshape(-1, 9), st.omega, self.last_action,
                         self.next_route() - st.pos, gamma - st.pos, on_path - st.pos, tangent, progress), -1)
        return {"depth": depth.unsqueeze(1), "student": own}

    def _episode_stats(self, ids, success, crashed, out, missed, time_out) -> dict[str, torch.Tensor]:
        stats = self.rewards.pop_episode_sums(ids)
        from_start = self.from_case_start[ids]
        slot = self.slot[ids]
        group = self._slot_group[slot]
        won_ids = success[ids]  # (M,) bool, indexed once for every use below
        won_from_start = won_ids[from_start]
        if self.multi_case:
            self.curriculum.update(won_from_start, group[from_start])
        else:
            self.curriculum.update(won_from_start)
        self.case_sampler.update(slot[from_start], won_from_start)
        ends = getattr(self.curriculum, "episode_ends", None)
        if ends is not None:
            case = slot if self.multi_case else None
            ends(self.s[ids] / self.path.length_of(case, len(ids)), won_ids, group if self.multi_case else None)
        stats["Episode/success"] = won_ids.float()
        stats["Episode/crash"] = crashed[ids].float()
        stats["Episode/out_of_bounds"] = out[ids].float()
        stats["Episode/missed_waypoint"] = missed[ids].float()
        stats["Episode/time_out"] = time_out[ids].float()
        won = ids[won_ids & from_start]
        if len(won):
            stats["Episode/flight_time_s"] = self.episode_length_buf[won].float() * self.dt
        if len(won_from_start):
            stats["Episode/success_from_case_start"] = won_from_start.float()
        if self.multi_case:  # per group: a map's world case; a bank's case kind, pooled over its layouts
            names = self.cases if self._slot_layout is None else range(self.num_groups)
            for k, name in enumerate(names):
                mine = from_start & (group == k)
                if mine.any():
                    stats[f"Episode/success_case{name}"] = won_ids[mine].float()
        for k, v in {**self.curriculum.state(), **self.case_sampler.state()}.items():
            stats[k] = torch.tensor([v], device=self.device)
        stats["Env/nonfinite_resets"] = torch.tensor([float(self.nonfinite_resets)], device=self.device)
        return stats
