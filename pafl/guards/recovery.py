"""Guard ``recovery``: take over on excessive tilt, low altitude while descending, a predicted contact or
a predicted exit from the flight volume, then brake and hover with a state-based controller (the
paper's HITL safety controller).

Watcher (true state, every control step), any of:

* ``tilt``: the thrust axis more than ``max_tilt_deg`` from world up;
* ``low``: below ``min_height`` above the floor of the flight volume while descending, or predicted
  there within ``horizon_s`` at the current vertical speed;
* ``contact``: the straight segment ``p -> p + v horizon_s`` comes within ``clearance`` of an
  obstacle;
* ``bounds``: a face of the flight volume (side, ceiling, floor) is nearer than the least distance that
  stops the approach to it (:meth:`RecoveryGuard.face_slack`) plus ``horizon_s`` of that approach, and
  reaching the goal cannot come first: the goal (where it is the env's next target) lies farther from
  the straight line along the velocity, before that line leaves the volume, than ``waypoint_radius``
  plus what full thrust sideways could still correct by the time the vehicle passes it
  (``0.5 a_max t^2``). A fast arrival still steering onto the goal is left alone (the Columns teacher
  arrives at 25 m/s, 2.5 m before the side it would need about 15 m to stop for, its line 0.3-0.6 m
  from the goal until the last steps); one that has missed the goal, or will certainly miss it, is
  braked.

Braking room (:meth:`RecoveryGuard.assess`, the take-over ``margin``): the obstacle-free straight
distance along the horizontal velocity minus the stopping distance of a reference manoeuvre of the
vehicle model (:meth:`RecoveryGuard.brake_distance`: the body-rate loop and motors respond, the thrust
axis turns at ``omega_max`` -- the present rotation first goes on for the loops' lag -- to full
horizontal braking; the vehicle falls freely while its thrust axis is more than 90 deg from up, and
the descent is then stopped ``min_height`` above the floor while the thrust left over brakes), or
the least slack to a face of the volume, whichever is smaller.

Recovery (normalised CTBR from the state, nominal model): a desired acceleration that

* vertically holds ``z_hold`` with a PD loop (while braking, faster than ``brake_speed``, ``z_hold``
  follows the vehicle and the damping is light: thrust goes to braking, not to climbing back; always
  ``min_height + hold_margin`` from floor and ceiling) and asks at least 1.2 times the deceleration
  that stops the descent predicted for when the thrust axis is upright again ``min_height`` above the
  floor (likewise the climb below the ceiling);
* horizontally brakes the velocity (``brake_gain``): where the take-over line was clear for the stop,
  along that line with a PD loop (``line_gains``) on the offset across it, so that the path stays where
  the braking room was measured; elsewhere along the velocity, pushed sideways (``repel_gain``) from
  walls and columns nearer than ``repel_distance`` to its straight path of the next
  ``dodge_horizon_s``; always pushed along the SDF gradient from obstacles nearer than
  ``repel_distance``;
* vertical first, the horizontal share limited by what ``0.9 a_max`` leaves (the offset correction and
  push before the brake).

The thrust axis is turned towards it at ``attitude_gain`` (body rates, yaw rate 0, the rate vector
saturated as a whole so that its direction holds) -- more than 90 deg away, through the upper
hemisphere (towards the bisector of the target and world up), so that a vehicle that flipped forward
swings its thrust back over the top, lifting, instead of sideways -- and the collective thrust is the
demand projected on the current thrust axis.
"""

from __future__ import annotations

import math

import torch

from pafl.dynamics import QuadParams, QuadState
from pafl.dynamics.base import GRAVITY
from pafl.guards.base import Guard
from pafl.math3d import quat_to_matrix
from pafl.registry import GUARDS
from pafl.worlds import World

_SDF_STEP = 0.02  # m, central differences of the SDF gradient
_THRUST_SHARE = 0.9  # of a_max the recovery may demand
_DODGE_SAMPLES = 11  # points along the predicted straight path
_FREE_RANGE_M, _FREE_STEP_M = 30.0, 0.05  # free distance ahead: how far and how finely it is sampled
_VERTICAL_STOP_FACTOR = 1.2  # the recovery asks this much more than the least vertical stop before the floor
_VERTICAL_STOP_ONSET = 0.1 * GRAVITY  # m/s^2, the vertical stop binds once it needs more than this
_BRAKE_KD = 1.0  # 1/s, vertical-speed damping while braking (the hold's D gain once braking is over)
_WALL_GRADIENT = 0.5  # horizontal part of the SDF gradient above which an obstacle is a wall (dodged sideways)


@GUARDS.register("recovery")
class RecoveryGuard(Guard):
    """Watcher + brake-and-hover controller.

    Args:
        quad, world, num_envs, device: see :class:`~pafl.guards.base.Guard`.
        max_tilt_deg: tilt that triggers, deg. min_height: m above the flight volume's floor.
        horizon_s: look-ahead of the low and contact predictions, and the reaction time added to the
            stopping distance of the bounds prediction, s. clearance: m, predicted contact distance.
        brake_gain: 1/s, horizontal velocity feedback. brake_speed: m/s, horizontal speed below which
            braking is over and the altitude is held. height_gains: (P 1/s^2, D 1/s) of the altitude hold.
        hold_margin: m, the hold altitude stays ``min_height + hold_margin`` from the floor and ceiling.
        repel_distance: m, obstacles nearer than this push the vehicle away. repel_gain: 1/s^2.
        dodge_horizon_s: s, look-ahead along the velocity for the sideways push.
        attitude_gain: 1/s, thrust-axis error -> body rate.
        line_gains: (P 1/s^2, D 1/s) on the offset across the take-over line while braking along it.
    """

    def __init__(self, quad: QuadParams, world: World, num_envs: int, device: str | torch.device = "cpu",
                 max_tilt_deg: float = 100.0, min_height: float = 0.5, horizon_s: float = 0.3,
                 clearance: float = 0.15, brake_gain: float = 8.0, brake_speed: float = 1.0,
                 height_gains: tuple[float, float] = (6.0, 4.0), hold_margin: float = 0.3,
                 repel_distance: float = 0.5, repel_gain: float = 60.0, dodge_horizon_s: float = 0.5,
                 attitude_gain: float = 10.0, line_gains: tuple[float, float] = (30.0, 10.0)):
        super().__init__(quad, world, num_envs, device)
        if not (0 < max_tilt_deg <= 180 and horizon_s >= 0 and clearance >= 0 and min_height >= 0):
            raise ValueError("guard 'recovery': need 0 < max_tilt_deg <= 180, horizon_s, clearance, min_height >= 0")
        self.cos_tilt = math.cos(math.radians(max_tilt_deg))
        self.min_height, self.horizon_s, self.clearance = min_height, horizon_s, clearance
        self.brake_gain, self.brake_speed, (self.kp_z, self.kd_z) = brake_gain, brake_speed, tuple(height_gains)
        self.hold_margin, self.repel_distance, self.repel_gain = hold_margin, repel_distance, repel_gain
        self.attitude_gain, self.dodge_horizon_s = attitude_gain, dodge_horizon_s
        self.floor = float(world.bounds_min[2])
        self.ceiling = float(world.bounds_max[2])
        self._lo = torch.tensor(world.bounds_min, dtype=torch.float32, device=self.device)
        self._hi = torch.tensor(world.bounds_max, dtype=torch.float32, device=self.device)
        keep = min_height + hold_margin
        self.z_range = (self.floor + keep, max(self.floor + keep, float(world.bounds_max[2]) - keep))
        self.z_hold = torch.zeros(num_envs, device=self.device)
        self.kp_line, self.kd_line = tuple(line_gains)
        # the straight line at take-over (origin, horizontal direction) and whether braking along it was clear
        self.line_origin = torch.zeros(num_envs, 3, device=self.device)
        self.line_dir = torch.zeros(num_envs, 3, device=self.device)
        self.on_line = torch.zeros(num_envs, dtype=torch.bool, device=self.device)
        self._omega_max = torch.tensor(quad.omega_max, device=self.device)
        self._lag = 1.0 / max(quad.rate_gain[:2]) + 2.0 * quad.motor_tau  # s, rate loop, then motors
        self._turn_rate = max(quad.omega_max[:2])  # rad/s, the thrust axis turns at most this fast
        self._coast = 1.0 / max(quad.rate_gain[:2]) + quad.motor_tau  # s the present rotation goes on
        self._up = torch.tensor([0.0, 0.0, 1.0], device=self.device)

    # ------------------------------------------------------------------ watcher
    def watch(self, state: QuadState, goal: torch.Tensor | None = None) -> torch.Tensor:
        p, v = state.pos, state.vel
        up = quat_to_matrix(state.quat)[:, 2, 2]  # world-z component of the thrust axis
        tilt = up < self.cos_tilt
        height = p[:, 2] - self.floor
        low = (v[:, 2] < 0) & ((height < self.min_height) | (height + v[:, 2] * self.horizon_s < self.min_height))
        ahead = p + v * self.horizon_s
        contact = ~self.world.geometry.segment_clear(p, ahead, self.clearance)
        bits = [tilt, low, contact, self.bounds_exit(state, goal)]
        return sum(b.long() << i for i, b in enumerate(bits))

    def exit_distance(self, p: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
        """``(M,)`` m along the velocity until the straight line leaves the flight volume (inf at rest)."""
        speed = v.norm(dim=-1, keepdim=True)
        v_hat = v / speed.clamp(min=1e-6)
        inf = torch.full_like(p, math.inf)
        to_hi = torch.where(v_hat > 1e-6, (self._hi - p) / v_hat.clamp(min=1e-6), inf)
        to_lo = torch.where(v_hat < -1e-6, (self._lo - p) / v_hat.clamp(max=-1e-6), inf)
        s = torch.minimum(to_hi, to_lo).amin(-1).clamp(min=0.0)
        return torch.where(speed[:, 0] > 1e-3, s, torch.full_like(s, math.inf))

    def face_slack(self, state: QuadState) -> torch.Tensor:
        """``(N, 6)`` m, per face of the flight volume (+x, +y, +z, -x, -y, -z): the gap to it minus the least
        distance that stops the approach to it (inf where the vehicle is not approaching). Sides: the
        braking manoeuvre of :meth:`brake_distance` on the speed towards the face; ceiling: cut the thrust;
        floor: turn upright and brake with full thrust."""
        p, v, q = state.pos, state.vel, self.quad
        gap = torch.cat((self._hi - p, p - self._lo), dim=-1)
        v_n = torch.cat((v, -v), dim=-1)  # approach speed to each face
        stop = torch.empty_like(gap)
        eye = torch.eye(3, device=p.device)
        for k, axis in ((0, 0), (1, 1), (3, 0), (4, 1)):
            normal = (eye[axis] if k < 3 else -eye[axis]).expand_as(p)
            d = self.brake_distance(v_n[:, k].clamp(min=0.0), normal, state)
            # a fall the floor would end anyway is the low rule's business: no side rule from it
            stop[:, k] = torch.where(torch.isinf(d), self.brake_distance(v_n[:, k].clamp(min=0.0), normal, state,
                                                                         vertical=False), d)
        stop[:, 2] = v_n[:, 2] * q.motor_tau + v_n[:, 2] ** 2 / (2 * GRAVITY)
        upright = torch.acos(quat_to_matrix(state.quat)[:, 2, 2].clamp(-1.0, 1.0))
        stop[:, 5] = v_n[:, 5] * (self._lag + upright / self._turn_rate) + v_n[:, 5] ** 2 / (2 * (q.a_max - GRAVITY))
        return torch.where(v_n > 0, gap - stop, torch.full_like(gap, math.inf))

    def bounds_exit(self, state: QuadState, goal: torch.Tensor | None = None) -> torch.Tensor:
        """``(N,)`` bool: the ``bounds`` rule (see the module doc). ``goal`` ``(N, 3)``: the goal of envs whose
        next target it is, NaN rows elsewhere (None: no goal to reach)."""
        p, v = state.pos, state.vel
        speed = v.norm(dim=-1)
        near = (self.face_slack(state) - torch.cat((v, -v), -1).clamp(min=0.0) * self.horizon_s < 0).any(-1)
        if goal is None or not near.any():
            return near
        v_hat = v / speed[:, None].clamp(min=1e-6)
        s_exit = self.exit_distance(p, v)
        s_goal = torch.minimum(((goal - p) * v_hat).sum(-1).clamp(min=0.0), s_exit)  # closest approach before exit
        miss = (p + s_goal[:, None] * v_hat - goal).norm(dim=-1)
        t_goal = s_goal / speed.clamp(min=1e-6)
        correctable = self.world.waypoint_radius + 0.5 * self.quad.a_max * t_goal**2
        reachable = torch.nan_to_num(miss, nan=math.inf) <= correctable
        return near & ~reachable

    def reset(self, ids: torch.Tensor) -> None:
        super().reset(ids)
        self.on_line[ids] = False

    def take_over(self, state: QuadState, new: torch.Tensor) -> None:
        p, v = state.pos, state.vel
        self.z_hold[new] = p[new, 2].clamp(*self.z_range)
        obstacle = self.obstacle_margin(state, new)
        self.margin[new] = torch.minimum(obstacle, self.face_slack(state)[new].amin(-1))
        v_h = torch.cat((v[new, :2], torch.zeros_like(v[new, :1])), dim=-1)
        speed_h = v_h.norm(dim=-1)
        self.line_origin[new] = p[new]
        self.line_dir[new] = v_h / speed_h[:, None].clamp(min=1e-6)
        self.on_line[new] = (obstacle > 0) & (speed_h > self.brake_speed)

    def assess(self, state: QuadState, ids: torch.Tensor | None = None) -> torch.Tensor:
        """The smaller of :meth:`obstacle_margin` and the least :meth:`face_slack` (see :meth:`Guard.assess`)."""
        if ids is None:
            ids = torch.ones(self.num_envs, dtype=torch.bool, device=self.device)
        return torch.minimum(self.obstacle_margin(state, ids), self.face_slack(state)[ids].amin(-1))

    def obstacle_margin(self, state: QuadState, ids: torch.Tensor) -> torch.Tensor:
        """``(M,)`` m for envs ``ids`` (bool ``(N,)``): the obstacle-free distance along the horizontal velocity
        minus the horizontal stopping distance (:meth:`stop_distance`)."""
        v_h = torch.cat((state.vel[:, :2], torch.zeros_like(state.vel[:, :1])), dim=-1)
        direction = v_h / v_h.norm(dim=-1, keepdim=True).clamp(min=1e-6)
        return self.free_distance(state.pos[ids], direction[ids]) - self.stop_distance(state)[ids]

    def free_distance(self, p: torch.Tensor, direction: torch.Tensor) -> torch.Tensor:
        """``(M,)`` m from ``p`` along the unit ``direction`` until within ``clearance`` of an obstacle (<= 30 m)."""
        s = torch.arange(0.0, _FREE_RANGE_M, _FREE_STEP_M, device=p.device)
        ray = p[:, None] + s[None, :, None] * direction[:, None]  # (M, S, 3)
        blocked = (self.world.geometry.sdf(ray.reshape(-1, 3)) < self.clearance).reshape(len(p), len(s))
        first = torch.where(blocked.any(-1), blocked.float().argmax(-1), len(s) - 1)
        return s[first]

    def stop_distance(self, state: QuadState) -> torch.Tensor:
        """``(N,)`` m flown horizontally until the horizontal velocity is braked to zero (:meth:`brake_distance`)."""
        v_h = torch.cat((state.vel[:, :2], torch.zeros_like(state.vel[:, :1])), dim=-1)
        speed_h = v_h.norm(dim=-1)
        return self.brake_distance(speed_h, v_h / speed_h[:, None].clamp(min=1e-6), state)

    def turn_angle(self, state: QuadState, target: torch.Tensor) -> torch.Tensor:
        """``(N,)`` rad the thrust axis has to turn to point along the unit ``target`` ``(N, 3)``: the angle now, plus
        ``1 / rate_gain + motor_tau`` of the present rotation where it turns the axis away (the body-rate loop
        and the motors take that long to reverse it)."""
        rot = quat_to_matrix(state.quat)
        b_z = rot[:, :, 2]
        cos = (b_z * target).sum(-1).clamp(-1.0, 1.0)
        b_z_dot = torch.cross((rot @ state.omega[:, :, None]).squeeze(-1), b_z, dim=-1)
        away = (-(b_z_dot * target).sum(-1) / torch.sqrt(1 - cos**2).clamp(min=1e-3)).clamp(min=0.0)
        return (torch.acos(cos) + away * self._coast).clamp(max=math.pi)

    def turn_time(self, state: QuadState, target: torch.Tensor) -> torch.Tensor:
        """``(N,)`` s until the thrust axis points along ``target``: the body-rate loop and the motors respond
        (``1 / rate_gain + 2 motor_tau``), then it turns :meth:`turn_angle` at ``omega_max``."""
        return self._lag + self.turn_angle(state, target) / self._turn_rate

    def until_upright(self, state: QuadState) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """``(t, z, v_z)``, each ``(N,)``: when the thrust axis is upright again (:meth:`turn_time`), and the height
        and vertical speed then: while the loops respond the motors keep their present thrust, then the axis
        turns, falling freely while it is more than 90 deg from up and lifting with the thrust the recovery
        may use (``0.9 a_max``) along the turning axis after that."""
        g, lag, w = GRAVITY, self._lag, self._turn_rate
        angle = self.turn_angle(state, self._up.expand_as(state.pos))
        lifting = angle.clamp(max=math.pi / 2)
        t_free, t_lift = (angle - lifting) / w, lifting / w
        a_now = state.motor.sum(-1) / self.quad.mass * quat_to_matrix(state.quat)[:, 2, 2] - g
        vz, z = state.vel[:, 2], state.pos[:, 2]
        z, vz = z + vz * lag + 0.5 * a_now * lag**2, vz + a_now * lag
        z, vz = z + vz * t_free - 0.5 * g * t_free**2, vz - g * t_free
        dv = _THRUST_SHARE * self.quad.a_max * torch.sin(lifting) / w  # the integral of a cos(angle) dt
        z, vz = z + vz * t_lift - 0.5 * g * t_lift**2 + 0.5 * dv * t_lift, vz - g * t_lift + dv
        return lag + t_free + t_lift, z, vz

    def brake_distance(self, speed: torch.Tensor, direction: torch.Tensor, state: QuadState,
                       vertical: bool = True) -> torch.Tensor:
        """``(N,)`` m flown along the horizontal unit ``direction`` ``(N, 3)`` while braking ``speed`` ``(N,)`` along
        it to zero, in the reference manoeuvre of the nominal model: the body-rate loop and the motors respond
        (``1 / rate_gain + 2 motor_tau``), the thrust axis turns at ``omega_max`` to full horizontal braking
        (``sqrt(a_max^2 - g^2)`` with the altitude held), meanwhile falling freely; then, with ``vertical``,
        the descent is arrested ``min_height`` above the floor at constant deceleration while the thrust left
        over brakes, then all of it does. inf where the floor cannot be avoided."""
        q, g = self.quad, GRAVITY
        a_side = math.sqrt(max(q.a_max**2 - g**2, 1e-6))
        axis = -a_side * direction
        axis[:, 2] = axis[:, 2] + g
        axis = axis / axis.norm(dim=-1, keepdim=True)
        t0 = self.turn_time(state, axis)  # braking starts
        if not vertical:
            return speed * t0 + speed**2 / (2 * a_side)
        t_up, z_up, vz = self.until_upright(state)
        room = z_up - self.floor - self.min_height
        falling = vz < 0
        a_up = torch.where(falling, vz**2 / (2 * room.clamp(min=1e-6)), torch.zeros_like(vz))
        feasible = ~falling | ((room > 0) & (g + a_up < q.a_max))
        a_h = torch.sqrt((q.a_max**2 - (g + a_up) ** 2).clamp(min=1e-6))  # braking while the descent is arrested
        t1 = (t_up + torch.where(falling, -vz / a_up.clamp(min=1e-6), torch.zeros_like(vz)) - t0).clamp(min=0.0)
        done_early = speed <= a_h * t1
        d1 = torch.where(done_early, speed**2 / (2 * a_h), speed * t1 - 0.5 * a_h * t1**2)
        d2 = torch.where(done_early, torch.zeros_like(speed), (speed - a_h * t1).clamp(min=0.0) ** 2 / (2 * a_side))
        return torch.where(feasible, speed * t0 + d1 + d2, torch.full_like(speed, math.inf))

    # ------------------------------------------------------------------ recovery controller
    def desired_acceleration(self, state: QuadState) -> torch.Tensor:
        """``(N, 3)`` world acceleration the recovery asks of the thrust (gravity included), m/s^2."""
        p, v = state.pos, state.vel
        a_max = _THRUST_SHARE * self.quad.a_max
        push = self._repulsion(p, v)
        # vertical: hold z_hold (PD; while braking z_hold follows the vehicle and the damping is light, so
        # that the thrust brakes instead of climbing back), and at least the deceleration that stops a
        # descent (climb) min_height above the floor (below the ceiling), with a safety factor
        braking = v[:, :2].norm(dim=-1) > self.brake_speed
        kd = torch.where(braking, torch.full_like(v[:, 2], _BRAKE_KD), torch.full_like(v[:, 2], self.kd_z))
        az = GRAVITY + self.kp_z * (self.z_hold - p[:, 2]) - kd * v[:, 2] + push[:, 2]
        # a tilted vehicle falls until it is upright again: stop the descent predicted for then
        _, z_up, vz_up = self.until_upright(state)
        vz = torch.minimum(v[:, 2], vz_up)
        room_down = (torch.minimum(p[:, 2], z_up) - self.floor - self.min_height).clamp(min=0.05)
        room_up = (self.ceiling - self.min_height - p[:, 2]).clamp(min=0.05)
        need = vz**2 / 2 * torch.where(vz < 0, 1 / room_down, 1 / room_up)  # deceleration that just stops it
        limit = GRAVITY - torch.sign(vz) * _VERTICAL_STOP_FACTOR * need
        bound = need > _VERTICAL_STOP_ONSET  # below: a gentle approach the PD loop may still speed up
        az = torch.where(bound & (vz < 0), torch.maximum(az, limit), torch.where(bound, torch.minimum(az, limit), az))
        az = az.clamp(0.2 * GRAVITY, a_max)
        budget = torch.sqrt((a_max**2 - az**2).clamp(min=0.0))
        # horizontal: brake the velocity. Where the take-over line was clear for the stop, along that line with
        # a PD loop on the offset across it (the path stays where the room was measured), the correction first
        # in the budget; elsewhere the brake and the push from obstacles share it
        v_h, d = v[:, :2], self.line_dir[:, :2]
        e = p[:, :2] - self.line_origin[:, :2]
        across = lambda x: x - (x * d).sum(-1, keepdim=True) * d  # noqa: E731
        a_across = -self.kp_line * across(e) - self.kd_line * across(v_h) + push[:, :2]
        a_across = a_across * (budget / a_across.norm(dim=-1).clamp(min=1e-9)).clamp(max=1.0)[:, None]
        a_along = -self.brake_gain * (v_h * d).sum(-1, keepdim=True) * d
        rest = torch.sqrt((budget**2 - (a_across**2).sum(-1)).clamp(min=0.0))
        on_line = a_across + a_along * (rest / a_along.norm(dim=-1).clamp(min=1e-9)).clamp(max=1.0)[:, None]
        free = -self.brake_gain * v_h + push[:, :2]
        free = free * (budget / free.norm(dim=-1).clamp(min=1e-9)).clamp(max=1.0)[:, None]
        a_h = torch.where(self.on_line[:, None], on_line, free)
        return torch.cat((a_h, az[:, None]), dim=-1)

    def recover(self, state: QuadState) -> torch.Tensor:
        # while braking the hold altitude follows the vehicle (within the floor/ceiling margins): thrust
        # goes to braking, not to climbing back; it stays where the vehicle is when braking ends
        braking = state.vel[:, :2].norm(dim=-1) > self.brake_speed
        self.z_hold = torch.where(braking, state.pos[:, 2].clamp(*self.z_range), self.z_hold)
        rot = quat_to_matrix(state.quat)
        b_z = rot[:, :, 2]
        a_des = self.desired_acceleration(state)
        target = a_des / a_des.norm(dim=-1, keepdim=True)
        # more than 90 deg to turn: aim between the target and world up first, so that the axis swings
        # over the top (thrust keeps lifting, no sideways push) rather than along the shortest arc
        over = ((b_z * target).sum(-1) < 0.0)[:, None]
        aim = torch.where(over, torch.nn.functional.normalize(target + self._up, dim=-1), target)
        axis = torch.cross(b_z, aim, dim=-1)
        sin_a, cos_a = axis.norm(dim=-1), (b_z * aim).sum(-1)
        angle = torch.atan2(sin_a, cos_a)
        # exactly upside down the axis is undefined: roll about body x
        axis = torch.where((sin_a < 1e-6)[:, None], rot[:, :, 0], axis / sin_a.clamp(min=1e-9)[:, None])
        err_b = (rot.transpose(-1, -2) @ (axis * angle[:, None])[:, :, None]).squeeze(-1)
        rates = self.attitude_gain * err_b / self._omega_max
        rates[:, 2] = 0.0
        # saturate the rate vector as a whole: clamping roll and pitch one by one would tilt the rotation
        # axis and swing the thrust sideways during a large turn
        rates = rates / rates.abs().amax(-1, keepdim=True).clamp(min=1.0)
        thrust = (self.quad.mass * (a_des * b_z).sum(-1)).clamp(0.0, self.quad.max_total_thrust)
        a0 = 2.0 * thrust / self.quad.max_total_thrust - 1.0
        return torch.cat((a0[:, None], rates), dim=-1).clamp(-1.0, 1.0)

    def _sdf_and_gradient(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """``(M, 3)`` points -> SDF ``(M,)`` and its gradient ``(M, 3)`` (central differences)."""
        eye = torch.eye(3, device=x.device) * _SDF_STEP
        probes = torch.cat((x[:, None] + eye, x[:, None] - eye), dim=1)  # (M, 6, 3)
        d = self.world.geometry.sdf(probes.reshape(-1, 3)).reshape(-1, 6)
        grad = torch.nan_to_num((d[:, :3] - d[:, 3:]) / (2 * _SDF_STEP), nan=0.0, posinf=0.0, neginf=0.0)
        return 0.5 * (d[:, :3] + d[:, 3:]).mean(-1), grad

    def _repulsion(self, p: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
        """``(N, 3)`` push away from obstacles nearer than ``repel_distance``: along the SDF gradient here, and,
        where the take-over line was not clear for the stop, sideways (horizontal, across the velocity) from the
        wall or column nearest to the straight path of the next ``dodge_horizon_s``, so that the brake also
        steers around what it is heading for."""
        if self.world.geometry.num_primitives == 0:
            return torch.zeros_like(p)
        n, k = len(p), _DODGE_SAMPLES
        d_here, g_here = self._sdf_and_gradient(p)
        t = torch.linspace(0.0, self.dodge_horizon_s, k, device=p.device)
        path = p[:, None] + t[None, :, None] * v[:, None]  # (N, K, 3)
        d_path = self.world.geometry.sdf(path.reshape(-1, 3)).reshape(n, k)
        nearest = path[torch.arange(n, device=p.device), d_path.argmin(-1)]
        d_near, g_near = self._sdf_and_gradient(nearest)
        # steer sideways only, across the horizontal velocity, and only from walls and columns: the altitude
        # hold owns the vertical (a floor's or ceiling's gradient has no sideways part to follow)
        v_h = torch.cat((v[:, :2], torch.zeros_like(v[:, :1])), dim=-1)
        v_h = v_h / v_h.norm(dim=-1, keepdim=True).clamp(min=1e-6)
        g_h = torch.cat((g_near[:, :2], torch.zeros_like(g_near[:, :1])), dim=-1)
        side = g_h - (g_h * v_h).sum(-1, keepdim=True) * v_h
        head_on = torch.cross(v_h, self._up.expand_as(v_h), dim=-1)
        side = torch.where((side.norm(dim=-1) < 1e-3)[:, None], head_on, side)
        side = side / side.norm(dim=-1, keepdim=True).clamp(min=1e-9)
        # dodge walls only, and only where braking along the take-over line could not stop short of them
        wall = ((g_h.norm(dim=-1) > _WALL_GRADIENT) & ~self.on_line)[:, None]
        strength = lambda d: self.repel_gain * (self.repel_distance - d).clamp(min=0.0)[:, None]  # noqa: E731
        return strength(d_here) * g_here + torch.where(wall, strength(d_near) * side, torch.zeros_like(side))
