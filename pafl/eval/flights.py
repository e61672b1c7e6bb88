"""Fly a policy: ``runs`` episodes per case from starts drawn uniformly around the case start."""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import torch

from pafl.dynamics import QuadParams
from pafl.env import FlightEnv
from pafl.env.flight_env import OBS_GROUP
from pafl.experiment import build_env
from pafl.guards import Guard
from pafl.math3d import wrap_angle, yaw_of
from pafl.registry import CURRICULA, check_keys
from pafl.transfer import Perturbations, TransferConfig

Policy = Callable[[Any], torch.Tensor]


@dataclass
class Flight:
    """One evaluated episode. ``pos``/``vel``: ``(T, 3)`` from start to where it ended."""

    success: bool
    outcome: str  # success | crash | out_of_bounds | missed_waypoint | time_out
    time_s: float
    pos: torch.Tensor
    vel: torch.Tensor
    guard_reasons: tuple[str, ...] = ()  # why the guard took over (empty: it did not)
    guard_margin_m: float | None = None  # at take-over: braking room to spare, m (Guard.assess; > 0: preventable)
    yaw_error_deg: float | None = None  # median over the flight's steps of |yaw − θ_dir| (r_pa's angle), degrees
    quat: torch.Tensor | None = None  # (T, 4) attitude beside pos (the last one held at the episode's end)

    @property
    def crashed(self) -> bool:
        """Ended in an obstacle or out of the flight volume."""
        return self.outcome in ("crash", "out_of_bounds")


@dataclass
class CaseResult:
    world: str
    case: int
    case_name: str
    flights: list[Flight] = field(default_factory=list)
    guard: str = "none"  # the guard that watched these flights

    @property
    def success_rate(self) -> float:
        return sum(f.success for f in self.flights) / max(1, len(self.flights))

    def times(self) -> torch.Tensor:
        return torch.tensor([f.time_s for f in self.flights if f.success])

    def summary(self) -> dict[str, Any]:
        t = self.times()
        outcomes = [f.outcome for f in self.flights]
        guarded = self.guard != "none"
        taken = [f for f in self.flights if f.guard_reasons]
        # crashes (and exits) of a guarded run the guard never took over: braking from the start would have
        # prevented them, so they count as preventable; after a take-over, those with braking room to spare
        unflagged = sum(f.crashed and not f.guard_reasons for f in self.flights) if guarded else 0
        return {
            "world": self.world, "case": self.case, "case_name": self.case_name, "runs": len(self.flights),
            "success_rate": self.success_rate,
            # how well the camera (body x) points along the visible path: median over flights of each flight's median
            "yaw_error_deg_median": _median([f.yaw_error_deg for f in self.flights]),
            "time_mean_s": float(t.mean()) if len(t) else None,
            "time_std_s": float(t.std(unbiased=False)) if len(t) else None,
            **{f"{o}_count": outcomes.count(o) for o in ("crash", "out_of_bounds", "missed_waypoint", "time_out")},
            "guarded": guarded, "guard": self.guard,
            "interventions": len(taken),
            "guarded_crashes": sum(f.crashed for f in taken),
            "unflagged_crashes": unflagged,
            "preventable_guarded_crashes": unflagged + sum(f.crashed and (f.guard_margin_m or 0.0) > 0.0
                                                           for f in taken),
            "intervention_reasons": {r: sum(r in f.guard_reasons for f in self.flights)
                                     for r in sorted({r for f in self.flights for r in f.guard_reasons})},
        }


def fly_case(env: FlightEnv, policy: Policy, transfer: Perturbations | None = None,
             guard: Guard | None = None, judge: Guard | None = None) -> list[Flight]:
    """Fly each of ``env.num_envs`` vehicles through its first episode (no curriculum).

    ``transfer`` delays and perturbs what the policy sees and does; ``guard`` watches the true state
    on the vehicle's side, after the action delay, and takes over where it fires (latched until the
    episode ends); from then on its commands reach the vehicle undelayed, and none of the policy's.
    ``judge`` (default: ``guard``) assesses the braking room at each take-over
    (:meth:`~pafl.guards.Guard.assess`): the same guard built on the flown vehicle judges by the true
    physics which crashes braking could have prevented.
    """
    judge = judge or guard
    n = env.num_envs
    reset = getattr(policy, "reset", None)
    obs, _ = env.reset()
    if transfer is not None:
        obs[OBS_GROUP] = transfer.reset(obs[OBS_GROUP])
    if guard is not None:
        guard.reset(torch.arange(n, device=env.device))
    reasons = torch.zeros(n, dtype=torch.long, device=env.device)
    margins = torch.full((n,), float("nan"), device=env.device)
    alive = torch.ones(n, dtype=torch.bool, device=env.device)
    pos = [env.dyn.state.pos.clone()]
    vel = [env.dyn.state.vel.clone()]
    quat = [env.dyn.state.quat.clone()]
    length = torch.zeros(n, dtype=torch.long, device=env.device)
    yaw_err = []  # per step (N,) |yaw - θ_dir| in degrees, NaN once an env's episode has ended
    ended_nan = torch.full((n,), float("nan"), device=env.device)
    outcome = ["time_out"] * n
    for _ in range(env.max_episode_length + 1):
        with torch.no_grad():
            action = policy(obs)
        if transfer is not None:
            action = transfer.act(action)
        if guard is not None:
            was = guard.active.clone()
            action, _ = guard(env.dyn.state, action, goal=next_goal(env))
            reasons = torch.where(alive, guard.reason, reasons)
            new = guard.active & ~was & alive
            if new.any():
                margins[new] = judge.assess(env.dyn.state, new)
        yaw_err.append(torch.where(alive, _yaw_error_deg(env), ended_nan))
        obs, _, done, extras = env.step(action)
        done = done.bool()
        if reset is not None:  # a policy with a hidden state (a recurrent student's actor) starts each episode afresh
            reset(done)
        if transfer is not None:
            obs[OBS_GROUP] = transfer.observe(obs[OBS_GROUP], done)
        if guard is not None and done.any():
            guard.reset(done.nonzero().squeeze(-1))
        p = torch.where(done[:, None], env.terminal_pos, env.dyn.state.pos)
        pos.append(torch.where(alive[:, None], p, pos[-1]))
        vel.append(torch.where(alive[:, None], env.dyn.state.vel, vel[-1]))
        quat.append(torch.where((alive & ~done)[:, None], env.dyn.state.quat, quat[-1]))  # done: already reset
        length += alive.long()
        ended = done & alive
        if ended.any():
            ep = extras["episode"]
            ids = done.nonzero().squeeze(-1).tolist()
            for k, i in enumerate(ids):
                if alive[i]:
                    for key in ("success", "out_of_bounds", "crash", "missed_waypoint", "time_out"):
                        if float(ep[f"Episode/{key}"][k]) > 0:
                            outcome[i] = key
                            break
        alive &= ~done
        if not alive.any():
            break
    P, V, Q = torch.stack(pos, 1).cpu(), torch.stack(vel, 1).cpu(), torch.stack(quat, 1).cpu()
    Y = torch.stack(yaw_err, 1).nanmedian(dim=1).values.cpu()
    flights = []
    for i in range(n):
        steps = int(length[i])
        flights.append(Flight(success=outcome[i] == "success", outcome=outcome[i], time_s=steps * env.dt,
                              pos=P[i, : steps + 1], vel=V[i, : steps + 1],
                              guard_reasons=tuple(Guard.reasons(int(reasons[i]))),
                              guard_margin_m=None if margins[i].isnan() else float(margins[i]),
                              yaw_error_deg=None if Y[i].isnan() else float(Y[i]), quat=Q[i, : steps + 1]))
    return flights


def _yaw_error_deg(env: FlightEnv) -> torch.Tensor:
    """``(N,)`` |yaw − θ_dir| in degrees, θ_dir the direction of γ(t) − p(t): the angle r_pa = exp(−|·|) scores."""
    st = env.dyn.state
    d = env.path.point_at(env.gamma_s, env.case_arg) - st.pos
    return torch.rad2deg(wrap_angle(yaw_of(st.quat) - torch.atan2(d[:, 1], d[:, 0])).abs())


def _median(values: list[float | None]) -> float | None:
    v = [x for x in values if x is not None]
    return float(torch.tensor(v).median()) if v else None


def next_goal(env: FlightEnv) -> torch.Tensor:
    """``(N, 3)``: the goal of the envs whose next target is the goal (every waypoint passed), NaN rows elsewhere."""
    goal = env.goal()
    return torch.where(env.heading_to_goal()[:, None], goal, torch.full_like(goal, float("nan")))


def start_curriculum(start: Any) -> dict[str, Any]:
    """The curriculum section of an evaluation env for ``eval.start``: None, around the case start (no
    curriculum); ``{fraction, speed}``, every flight from that point of the guiding path (``path_point``)."""
    if start is None:
        return {"name": "none"}
    if not isinstance(start, Mapping):
        raise ValueError(f"eval.start={start!r}: give null (the case start) or {{fraction: <0..1>, speed: <m/s>}}")
    check_keys(start, ("fraction", "speed"), "eval.start")
    try:
        CURRICULA.build_section({"name": "path_point", **start}, "eval.start")
    except (TypeError, ValueError) as e:
        raise ValueError(f"eval.start: {e}") from None
    return {"name": "path_point", **start}


def evaluation_env(cfg: dict[str, Any], case: int, runs: int, **overrides: Any) -> FlightEnv:
    """An env for evaluation: its own seed per case, ``runs`` vehicles, starts around the case start (no
    curriculum) or, with ``eval.start``, at one point of the guiding path (:func:`start_curriculum`); the flown
    vehicle carries the ``transfer`` section's mass and thrust mismatch."""
    cfg = copy.deepcopy(cfg)
    cfg["curriculum"] = start_curriculum((cfg.get("eval") or {}).get("start"))
    quad = overrides.pop("quad", None) or QuadParams.from_dict(dict(cfg["quad"]))
    overrides["quad"] = TransferConfig.from_dict(cfg.get("transfer")).flown_quad(quad)
    return build_env(cfg, num_envs=runs, case=case, seed=int(cfg["seed"]) + 1000 + case, **overrides)


def bank_env(cfg: dict[str, Any], world: Any, runs: int, seed_offset: int = 1000, **overrides: Any) -> FlightEnv:
    """An env flying every case of a bank of drawn layouts (:class:`pafl.worlds.bank.LayoutBank`) ``runs`` times:
    vehicle ``i`` flies case ``i mod C`` from around its start (no curriculum), with the flown vehicle's transfer
    mismatch as :func:`evaluation_env`."""
    cfg = copy.deepcopy(cfg)
    cfg["curriculum"] = start_curriculum((cfg.get("eval") or {}).get("start"))
    cfg["env"] = {**(cfg.get("env") or {}), "cases": "all", "case_sampler": {"name": "in_order"}}
    quad = overrides.pop("quad", None) or QuadParams.from_dict(dict(cfg["quad"]))
    overrides["quad"] = TransferConfig.from_dict(cfg.get("transfer")).flown_quad(quad)
    return build_env(cfg, num_envs=len(world.cases) * runs, seed=int(cfg["seed"]) + seed_offset, world=world,
                     **overrides)


def bank_cases(env: FlightEnv) -> torch.Tensor:
    """``(N,)`` long: the bank case each vehicle of a :func:`bank_env` flies in its first episode (``i mod C``)."""
    return torch.arange(env.num_envs) % len(env.cases)
