"""The six terms of the paper's stage reward (Song et al., ICRA 2023, eq. 2):

``r = k_p r_p + k_s s(p) + k_wp r_wp + k_obs r_obs + k_omega ||omega|| + k_pa r_pa``.

plus ``success``, a terminal reward that is not among the paper's six (see its docstring).
Each returns the unweighted term ``(N,)``; the weights ``k`` live in ``configs/reward/*.yaml``.
"""

from __future__ import annotations

import torch

from pafl.math3d import wrap_angle
from pafl.registry import REWARDS
from pafl.rewards.composer import RewardState


def path_scale(state: RewardState, dmax: float | None) -> torch.Tensor:
    """``exp(dmax - d)`` where the distance d to the guiding path exceeds ``dmax``, else 1.

    The paper is silent on how far from the path progress still counts; this follows the third-party
    reading (shared/reference: ``s_gd``). ``dmax = None`` turns the scaling off.
    """
    if dmax is None:
        return torch.ones_like(state.path_dist)
    return torch.exp((dmax - state.path_dist).clamp(max=0.0))


def speed_scale(state: RewardState, vmax: float | None, vmin: float | None) -> torch.Tensor:
    """``10^(vmax - |v|)`` above ``vmax``, ``10^(|v| - vmin)`` below ``vmin``, else 1 (speeds in m/s).

    FlightBench's s_vmax * s_vmin (shared/reference): progress stops paying where the vehicle flies faster
    than ``vmax`` (a tenth per m/s over it), so a policy is not drawn into speeds it cannot brake from, and
    where it creeps slower than ``vmin``. ``None`` switches either side off; both off (the default) is 1.
    """
    scale = torch.ones_like(state.path_dist)
    if vmax is None and vmin is None:
        return scale
    speed = state.vel.norm(dim=-1)
    if vmax is not None:
        scale = scale * torch.pow(10.0, (vmax - speed).clamp(max=0.0))
    if vmin is not None:
        scale = scale * torch.pow(10.0, (speed - vmin).clamp(max=0.0))
    return scale


@REWARDS.register("progress")
def progress(state: RewardState, dmax: float | None = None, vmax: float | None = None,
             vmin: float | None = None) -> torch.Tensor:
    """r_p: progress along the guiding path this step, s(p_t) - s(p_{t-1}) (m), times
    :func:`path_scale` and :func:`speed_scale`."""
    return state.progress * path_scale(state, dmax) * speed_scale(state, vmax, vmin)


@REWARDS.register("reached_distance")
def reached_distance(state: RewardState, dmax: float | None = None, normalized: bool = False,
                     vmax: float | None = None, vmin: float | None = None) -> torch.Tensor:
    """s(p): the arc length reached along the guiding path (m; a fraction of the path length when
    ``normalized``), times :func:`path_scale` and :func:`speed_scale`.

    On long tracks the metre form pays more per step for hovering far along than finishing pays
    (Racing MW: 0.01 x 80 m = 0.8 per step); ``normalized`` keeps it below k_s per step.
    """
    s = state.s / state.path_length if normalized else state.s
    return s * path_scale(state, dmax) * speed_scale(state, vmax, vmin)


@REWARDS.register("waypoint")
def waypoint(state: RewardState) -> torch.Tensor:
    """r_wp: ``exp(-d / radius)`` when the next target is reached (d: closest approach), else 0."""
    return state.waypoint


@REWARDS.register("obstacle")
def obstacle(state: RewardState, penalty: float = 10.0) -> torch.Tensor:
    """r_obs: ``penalty`` on the step of a collision or of leaving the bounds (the episode ends).

    The paper's k_obs = -0.5 multiplies it; ``penalty = 10`` follows the third-party reading's crash
    value of -10 (shared/reference), so a crash costs 5 reward units with the paper's weight.
    """
    return penalty * state.collided


@REWARDS.register("missed_waypoint")
def missed_waypoint(state: RewardState) -> torch.Tensor:
    """1 on the step the episode ends on a missed waypoint (a pafl addition, not in the paper; off in ``pa``).

    Why: a miss ends the episode like a crash, but without this term it costs nothing on that step, while the
    crash costs k_obs x penalty = 5 units; a policy can learn to fly past a hard gate rather than risk the
    obstacles around it. A negative weight prices the miss (``-5.0``: as much as a crash).
    """
    return state.missed


@REWARDS.register("body_rate")
def body_rate(state: RewardState) -> torch.Tensor:
    """||omega||: norm of the body rates (rad/s)."""
    return state.omega.norm(dim=-1)


@REWARDS.register("action_rate")
def action_rate(state: RewardState) -> torch.Tensor:
    """||a_t - a_(t-1)||²: how far the normalised command moved in one step (a pafl addition, not in the paper; the
    action-rate penalty of legged-robot RL). With a negative weight it prices chattering: a teacher that dithers its
    rates step to step flies, but a student that sees only depth and its own state cannot learn the dither."""
    return (state.action - state.prev_action).square().sum(dim=-1)


@REWARDS.register("perception_aware")
def perception_aware(state: RewardState, baseline: float = 0.0) -> torch.Tensor:
    """r_pa = exp(-|theta_yaw - theta_dir|) - ``baseline``, angle difference wrapped to [-pi, pi).

    The paper's term is ``baseline = 0``: positive every step, so each step of flight pays up to k_pa
    whatever the heading, a small reward for flying longer. ``baseline = 1`` (a pafl option) makes it a
    penalty, ``r_pa - 1 <= 0``, with the same gradient in yaw and no reward for time spent.
    """
    return torch.exp(-wrap_angle(state.yaw - state.dir_yaw).abs()) - baseline


@REWARDS.register("time")
def elapsed(state: RewardState) -> torch.Tensor:
    """dt, the seconds this step lasted (a pafl addition, not in the paper): with a negative weight, a cost per
    second of flight, the plain form of minimum time. The paper's stage reward has none; its positive s(p) and
    r_pa pay for time spent instead (docs/rewards.md)."""
    return torch.full_like(state.progress, state.dt)


@REWARDS.register("success")
def success(state: RewardState) -> torch.Tensor:
    """1 on the step the goal is reached after every waypoint (a pafl addition, not in the paper).

    Why: the paper's s(p) and r_pa terms are positive every step, so a vehicle that hovers just
    short of the goal collects about (k_s s + k_pa) / (1 - gamma) ~ 18 reward units, more than the
    5.5 that reaching the goal pays; with time-outs bootstrapped, loitering then beats arriving.
    A terminal success reward larger than that removes the incentive; weight 0 removes the term.
    """
    return state.success
