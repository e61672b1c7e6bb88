"""The classical policy: plan a minimum-time PMM trajectory with the full map, track it at 50 Hz.

``policy: {name: classical, time_scale, planner: {...}, controller: {name: geometric, ...}}``
(``configs/policy/classical.yaml``). Built per evaluation env by :func:`policy_loader` (the
:data:`pafl.eval.evaluate.PolicyLoader` signature), it reads the env it flies in (world, guiding path,
case, vehicle state): a classical planner has the map by design. Each vehicle gets its own trajectory
from where its episode starts (the evaluation's random start), planned when the env reports a fresh
episode, warm-started from the case's nominal plan (where that route is not made clear in
``_START_ROUNDS`` rounds, the vehicle flies the nominal plan, counted in ``plan_fallbacks``);
``time_scale`` λ >= 1 flies it slower, ``p(t / λ)`` (velocities / λ, accelerations / λ²).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

import numpy as np
import torch

from pafl.classical.controller import Reference
from pafl.classical.planner import PlanError, PlannerConfig, PMMPlanner, Trajectory
from pafl.classical.route import CollisionCheck, plan_case, plan_collision_free
from pafl.dynamics import QuadParams
from pafl.math3d import yaw_of
from pafl.registry import CONTROLLERS, POLICIES, RegistryError, from_section

_PLANS: dict[tuple, Trajectory | None] = {}  # (world, map, path, case, start, settings) -> plan, every time scale
_START_ROUNDS = 3  # via-ball rounds for a drawn start's plan (warm from the nominal route) before falling back


@POLICIES.register("classical")
class ClassicalPolicy:
    """Planner + tracking controller behind the policy interface: ``policy(obs) -> (N, 4)`` actions in [-1, 1].

    Args:
        env: the (single-case) evaluation env it flies in. quad: the nominal vehicle (planning and control).
        time_scale: λ >= 1, the trajectory is flown λ times slower. lookahead_s: s, the reference acceleration
            is taken this far ahead (the rate loop and motors lag). planner: :class:`PlannerConfig` fields.
        controller: ``{name: <registered controller>, **gains}``.
    """

    def __init__(self, env, quad: QuadParams, time_scale: float = 1.0, lookahead_s: float = 0.04,
                 planner: Mapping[str, Any] | None = None, controller: Mapping[str, Any] | None = None):
        if not float(time_scale) >= 1.0:
            raise ValueError(f"policy.time_scale={time_scale} must be >= 1 (1 flies the minimum-time plan)")
        if lookahead_s < 0:
            raise ValueError(f"policy.lookahead_s={lookahead_s} must be >= 0")
        self.env, self.quad, self.time_scale, self.lookahead_s = env, quad, float(time_scale), float(lookahead_s)
        self.controller_name, self.controller = _controller(controller or {"name": "geometric"}, quad, env.device)
        self.planner_cfg = from_section(PlannerConfig, planner, "policy.planner", error=ValueError)
        self.planner = PMMPlanner(self.planner_cfg, quad.a_max)
        self.check = CollisionCheck(env.world, env.cfg.clearance + self.planner_cfg.margin,
                                    self.planner_cfg.samples_per_segment)
        self.what = f"{env.world.name}/{env.case.name}"
        # the map and the guiding path (the 'path' mode's via balls) belong to every plan's key: a world edited in
        # place or planned with other path.* settings must not reuse another's plan
        self._key = (env.world.name, env.world.geometry.digest(), tuple(env.path.vertices.flatten().tolist()),
                     env.case)
        self.nominal = self._plan(np.asarray(env.case.start, dtype=float), None)
        n = env.num_envs
        self._start = torch.full((n, 3), float("nan"), device=env.device)
        self._plans: list[Trajectory | None] = [None] * n
        self._yaw = torch.zeros(n, device=env.device)
        self._ref = _Batch(n, env.device)
        self.fallbacks = 0  # starts flown on the nominal plan (their own was not clear within _START_ROUNDS)

    # ------------------------------------------------------------------ planning
    def _plan(self, start: np.ndarray, guess: Trajectory | None) -> Trajectory | None:
        """The plan from ``start``: the case's (both modes) without ``guess``; else ``guess``'s route from
        ``start`` repaired in ``_START_ROUNDS`` rounds, or None where that fails. Cached, failures too."""
        path = self.env.path
        key = (*self._key, tuple(np.round(start, 6)), self.planner_cfg, self.quad.a_max, self.check.clearance)
        if key not in _PLANS:
            if guess is None:
                _PLANS[key] = plan_case(self.planner, self.check, path, self.env.case, start, np.zeros(3), self.what)
            else:
                try:
                    _PLANS[key] = plan_collision_free(self.planner, self.check, path, start, np.zeros(3),
                                                      copy.deepcopy(guess.route), guess, self.what, _START_ROUNDS)
                except PlanError:
                    _PLANS[key] = None
        return _PLANS[key]

    def _replan(self) -> None:
        """Plan for every env whose episode just started somewhere new."""
        st = self.env.dyn.state
        fresh = (self.env.episode_length_buf == 0) & ~(st.pos == self._start).all(-1)
        ids = fresh.nonzero().squeeze(-1).tolist()
        for i in ids:
            start = st.pos[i].double().cpu().numpy()
            plan = self._plan(start, self.nominal)
            if plan is None:  # the nominal route is not repaired from here in a few rounds: fly the nominal plan
                plan = self.nominal
                self.fallbacks += 1
            self._plans[i] = plan
            self._ref.set(i, plan)
        if ids:
            self._start[ids] = st.pos[ids]
            self._yaw[ids] = yaw_of(st.quat[ids])

    # ------------------------------------------------------------------ control
    def __call__(self, obs: Any) -> torch.Tensor:
        self._replan()
        env, lam = self.env, self.time_scale
        t = env.episode_length_buf.to(torch.float32) * env.dt / lam  # trajectory time
        pos, vel, _ = self._ref.at(t)
        _, _, acc = self._ref.at(t + self.lookahead_s / lam)
        ref = Reference(pos, vel / lam, acc / lam**2, self._yaw)  # p(t / λ): v / λ, a / λ²
        thrust, rates = self.controller(env.dyn.state, ref)
        q = env.dyn.quad
        a0 = 2.0 * thrust / q.max_total_thrust - 1.0
        return torch.cat((a0[:, None], rates / torch.tensor(q.omega_max, device=env.device)), -1).clamp(-1.0, 1.0)

    def summary(self) -> dict[str, Any]:
        """Row fields for the evaluation table: the plan, the time scale, the controller."""
        flown = [p.duration for p in self._plans if p is not None]
        return {"time_scale": self.time_scale, "plan_time_s": self.nominal.duration,
                "plan_time_scaled_s": self.time_scale * self.nominal.duration,
                "plan_time_flown_mean_s": float(np.mean(flown)) if flown else None,
                "plan_route_points": len(self.nominal.route), "plan_mode": self.nominal.route.mode,
                "controller": self.controller_name, "plan_fallbacks": self.fallbacks}


class _Batch:
    """Every env's trajectory as padded tensors, evaluated at a time per env; past its end a trajectory
    holds its last point at rest."""

    def __init__(self, n: int, device: torch.device):
        self.n, self.device = n, device
        self.t0 = torch.zeros(n, 1, device=device)
        self.p0 = torch.zeros(n, 1, 3, device=device)
        self.v0 = torch.zeros(n, 1, 3, device=device)
        self.acc = torch.zeros(n, 1, 3, device=device)
        self.end = torch.zeros(n, 3, device=device)
        self.duration = torch.zeros(n, device=device)
        self.gravity_w = torch.tensor([0.0, 0.0, -9.81], device=device)

    def set(self, i: int, traj: Trajectory) -> None:
        J = len(traj.t0)
        if J > self.t0.shape[1]:  # grow the padding (rows past a trajectory's end are never selected)
            pad = J - self.t0.shape[1]
            self.t0 = torch.cat((self.t0, torch.full((self.n, pad), float("inf"), device=self.device)), 1)
            self.p0, self.v0, self.acc = (torch.cat((x, x.new_zeros(self.n, pad, 3)), 1)
                                          for x in (self.p0, self.v0, self.acc))
        f = lambda a: torch.as_tensor(a, dtype=torch.float32, device=self.device)  # noqa: E731
        self.t0[i] = float("inf")
        self.t0[i, :J], self.p0[i, :J] = f(traj.t0), f(traj.p0)
        self.v0[i, :J], self.acc[i, :J] = f(traj.v0), f(traj.acc)
        self.end[i] = f(traj.points[-1])
        self.duration[i] = traj.duration

    def at(self, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Position, velocity, kinematic acceleration ``(N, 3)`` at trajectory times ``t`` ``(N,)`` s."""
        j = (torch.searchsorted(self.t0, t[:, None].contiguous(), right=True) - 1).clamp(min=0)
        rows = torch.arange(self.n, device=self.device)[:, None]
        tau = (t[:, None] - self.t0.gather(1, j)).clamp(min=0.0)
        p0, v0, a = self.p0[rows, j][:, 0], self.v0[rows, j][:, 0], self.acc[rows, j][:, 0]
        pos, vel = p0 + v0 * tau + 0.5 * a * tau**2, v0 + a * tau
        done = (t >= self.duration)[:, None]
        z = torch.zeros_like(pos)
        return torch.where(done, self.end, pos), torch.where(done, z, vel), torch.where(done, z, a)


def _controller(section: Mapping[str, Any], quad: QuadParams, device) -> tuple[str, Any]:
    """Build ``policy.controller`` (``{name, **gains}``); errors name the key."""
    try:
        name, _ = CONTROLLERS.check_section(section, "policy.controller", provided=("quad", "device"))
    except RegistryError as e:
        raise RegistryError(f"policy.controller: {e}") from None
    return name, CONTROLLERS.build_section(section, "policy.controller", quad=quad, device=device)


def policy_loader(cfg: Mapping[str, Any], checkpoint: Any, env) -> ClassicalPolicy:
    """A :data:`pafl.eval.evaluate.PolicyLoader` for ``cfg["policy"]`` (``checkpoint`` is unused: nothing is
    learned). The nominal vehicle ``cfg["quad"]`` plans and controls; the env flies its own (``transfer``)."""
    section = cfg.get("policy")
    if not section:
        raise RegistryError("config has no 'policy' section: add policy=classical (configs/policy/classical.yaml)")
    try:
        POLICIES.check_section(section, "policy", provided=("env", "quad"))
    except RegistryError as e:
        raise RegistryError(f"policy: {e}") from None
    return POLICIES.build_section(section, "policy", env=env, quad=QuadParams.from_dict(dict(cfg["quad"])))
