"""PyBullet rigid-body backend behind the :class:`~pafl.dynamics.base.Dynamics` contract.

The action path is the analytic backend's, shared code (:class:`~pafl.dynamics.control.RotorController`):
body-rate controller with gyroscopic feed-forward -> allocation with per-motor limits -> exact
first-order motors, once per physics substep. Its wrench goes to a PyBullet rigid body (DIRECT mode)
as an external force and torque in the body (link) frame; gravity is the engine's, linear drag an
external force, PyBullet's own damping is off and sleeping is disabled. The engine integrates the body
(semi-implicit Euler, Featherstone base with gyroscopic term) at the same substep as the analytic
backend (``dt / substeps``, 5 ms by default).

Many envs: every vehicle is one body; ``bodies_per_client`` of them share one DIRECT client (0: all
in one). Collision filter groups keep vehicles from touching each other (group 1, mask 2) while they
still touch obstacles (group 2, mask 1). One client with all bodies is the default: measured in
``docs/transfer.md``, it beats one client per vehicle because each client steps its own copy of the
world and pays its own per-step overhead, in a single Python thread.

Obstacles: :meth:`load_obstacles` builds the world's primitives as static collision shapes in every
client (cylinders and yawed boxes exactly, annuli as closed triangle meshes of ``ANNULUS_SEGMENTS``
sectors); :meth:`contacts` reports engine contact of each vehicle (a sphere of ``collision_radius``)
with them during the last control step. A client that dies mid-run raises :class:`PyBulletError`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math

import torch

from pafl.dynamics.base import GRAVITY, Dynamics, QuadParams
from pafl.dynamics.control import RotorController
from pafl.math3d import quat_to_matrix
from pafl.registry import DYNAMICS

ANNULUS_SEGMENTS = 48  # sectors of the triangle mesh of a circular gate (radial error 0.2 % of r)
_VEHICLE_GROUP, _OBSTACLE_GROUP = 1, 2
_SHAPES = {"cylinders", "box_center", "box_half", "box_yaw", "annuli"}  # Geometry fields built here
_NOT_SHAPES = {"offsets"}  # Geometry fields that are no shape (which rows belong to which layout)


class PyBulletError(RuntimeError):
    """PyBullet is missing, a client died, or a world holds a shape this backend cannot build."""


def _pybullet():
    try:
        import pybullet
    except ImportError:
        raise PyBulletError("dynamics 'pybullet' needs the pybullet package: pip install 'pafl[pybullet]'") from None
    return pybullet


@DYNAMICS.register("pybullet")
class PyBulletDynamics(Dynamics):
    """Quadrotors as PyBullet rigid bodies driven by the shared rotor model.

    Args:
        quad, num_envs, dt, substeps, device: as :class:`~pafl.dynamics.base.Dynamics`.
        bodies_per_client: vehicles per DIRECT client; 0 puts all of them in one client.
        collision_radius: m, radius of each vehicle's collision sphere for engine contacts.
    """

    def __init__(self, quad: QuadParams, num_envs: int, dt: float = 0.02, substeps: int = 4,
                 device: str | torch.device = "cpu", bodies_per_client: int = 0, collision_radius: float = 0.15):
        super().__init__(quad, num_envs, dt, substeps, device)
        if bodies_per_client < 0 or collision_radius <= 0:
            raise ValueError("dynamics 'pybullet': need bodies_per_client >= 0 and collision_radius > 0")
        self.p = _pybullet()
        self._h = dt / substeps
        self._rotors = RotorController(quad, self._h, self.device)
        self.collision_radius = collision_radius
        per = bodies_per_client or num_envs
        self._clients: list[int] = []
        self._bodies: list[list[int]] = []  # per client, body id of each of its envs (in env order)
        self._env_of: list[dict[int, int]] = []  # per client, body id -> env index
        self._steps = 0
        self._contact = torch.zeros(num_envs, dtype=torch.bool, device=self.device)
        self._rot = torch.eye(3, device=self.device).repeat(num_envs, 1, 1)  # R(quat) of the state
        try:
            for start in range(0, num_envs, per):
                self._add_client(range(start, min(num_envs, start + per)))
        except BaseException:
            self.close()
            raise
        self.reset(torch.arange(num_envs), self.state.pos.clone(), self.state.quat.clone())

    # ------------------------------------------------------------------ construction
    def _add_client(self, envs: range) -> None:
        p = self.p
        c = p.connect(p.DIRECT)
        if c < 0:
            raise PyBulletError("pybullet: could not open a DIRECT client")
        self._clients.append(c)
        p.setGravity(0.0, 0.0, -GRAVITY, physicsClientId=c)
        p.setTimeStep(self._h, physicsClientId=c)
        p.setPhysicsEngineParameter(numSubSteps=0, physicsClientId=c)
        sphere = p.createCollisionShape(p.GEOM_SPHERE, radius=self.collision_radius, physicsClientId=c)
        q = self.quad
        bodies = []
        for _ in envs:
            b = p.createMultiBody(q.mass, sphere, -1, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0], physicsClientId=c)
            p.changeDynamics(b, -1, localInertiaDiagonal=list(q.inertia), linearDamping=0.0, angularDamping=0.0,
                             activationState=p.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c)
            p.setCollisionFilterGroupMask(b, -1, _VEHICLE_GROUP, _OBSTACLE_GROUP, physicsClientId=c)
            bodies.append(b)
        self._bodies.append(bodies)
        self._env_of.append({b: i for b, i in zip(bodies, envs)})

    def load_obstacles(self, geometry) -> None:
        """Build ``geometry``'s primitives (a :class:`~pafl.geometry.Geometry`) as static shapes in every client.

        Raises:
            PyBulletError: naming the shape, when the geometry holds a kind this backend cannot build.
        """
        extra = [f.name for f in dataclasses.fields(geometry)
                 if f.name not in _SHAPES | _NOT_SHAPES and isinstance(getattr(geometry, f.name), torch.Tensor)
                 and len(getattr(geometry, f.name))]
        if getattr(geometry, "num_layouts", 1) != 1:  # drawn worlds: each env its own layout
            raise PyBulletError(f"dynamics 'pybullet' builds one layout for every env; this geometry holds "
                                f"{geometry.num_layouts} (a drawn world): use dynamics=analytic")
        if extra:
            raise PyBulletError(f"dynamics 'pybullet' cannot represent obstacle shape(s) {extra} of this world; "
                                f"it builds cylinders, boxes and annuli")
        for c in self._clients:
            for row in geometry.cylinders.tolist():
                self._static(c, self._cylinder(c, row), [row[0], row[1], 0.5 * (row[3] + row[4])], 0.0)
            for ctr, half, yaw in zip(geometry.box_center.tolist(), geometry.box_half.tolist(),
                                      geometry.box_yaw.tolist()):
                self._static(c, self.p.createCollisionShape(self.p.GEOM_BOX, halfExtents=half, physicsClientId=c),
                             ctr, yaw)
            for row in geometry.annuli.tolist():
                self._static(c, self._annulus(c, *row[4:7]), row[0:3], row[3])

    def _cylinder(self, c: int, row: list[float]) -> int:
        _, _, r, z0, z1 = row
        return self.p.createCollisionShape(self.p.GEOM_CYLINDER, radius=r, height=z1 - z0, physicsClientId=c)

    def _annulus(self, c: int, r_in: float, r_out: float, half_t: float) -> int:
        """A closed triangle mesh of a flat ring, normal along local x (as :mod:`pafl.geometry`)."""
        k = ANNULUS_SEGMENTS
        verts = []
        for j in range(k):
            a = 2 * math.pi * j / k
            for r in (r_in, r_out):
                for x in (-half_t, half_t):
                    verts.append([x, r * math.cos(a), r * math.sin(a)])
        idx = []
        for j in range(k):
            v = lambda jj, ri, xi: 4 * (jj % k) + 2 * ri + xi  # noqa: E731
            for quad in ((v(j, 0, 1), v(j, 1, 1), v(j + 1, 1, 1), v(j + 1, 0, 1)),   # front face (+x)
                         (v(j, 1, 0), v(j, 0, 0), v(j + 1, 0, 0), v(j + 1, 1, 0)),   # back face
                         (v(j, 1, 1), v(j, 1, 0), v(j + 1, 1, 0), v(j + 1, 1, 1)),   # outer wall
                         (v(j, 0, 0), v(j, 0, 1), v(j + 1, 0, 1), v(j + 1, 0, 0))):  # inner wall
                idx += [quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]]
        return self.p.createCollisionShape(self.p.GEOM_MESH, vertices=verts, indices=idx,
                                           flags=self.p.GEOM_FORCE_CONCAVE_TRIMESH, physicsClientId=c)

    def _static(self, c: int, shape: int, pos: list[float], yaw: float) -> None:
        p = self.p
        orn = [0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)]
        b = p.createMultiBody(0.0, shape, -1, pos, orn, physicsClientId=c)
        p.setCollisionFilterGroupMask(b, -1, _OBSTACLE_GROUP, _VEHICLE_GROUP, physicsClientId=c)

    # ------------------------------------------------------------------ contract
    def reset(self, env_ids: torch.Tensor, pos: torch.Tensor, quat: torch.Tensor,
              vel: torch.Tensor | None = None, omega: torch.Tensor | None = None) -> None:
        super().reset(env_ids, pos, quat, vel, omega)
        s, ids = self.state, env_ids.tolist()
        self._rot[env_ids] = quat_to_matrix(s.quat[env_ids])
        omega_w = (self._rot[env_ids] @ s.omega[env_ids, :, None]).squeeze(-1)
        rows = zip(ids, s.pos[env_ids].tolist(), s.quat[env_ids].tolist(), s.vel[env_ids].tolist(), omega_w.tolist())
        with self._reporting():
            for i, p_w, (w, x, y, z), v_w, om_w in rows:
                c, b = self._where(i)
                self.p.resetBasePositionAndOrientation(b, p_w, [x, y, z, w], physicsClientId=c)
                self.p.resetBaseVelocity(b, v_w, om_w, physicsClientId=c)
        self._contact[env_ids] = False

    def step(self, thrust: torch.Tensor, rates: torch.Tensor) -> None:
        s, q, p = self.state, self.quad, self.p
        self._contact[:] = False
        zero = [0.0, 0.0, 0.0]
        with self._reporting():
            for _ in range(self.substeps):
                s.motor, w, _ = self._rotors.step(thrust, rates, s.omega, s.motor)
                force_b = (self._rot.transpose(-1, -2) @ (-q.drag * s.vel)[:, :, None]).squeeze(-1)
                force_b[:, 2] += w[:, 0]
                forces, torques, i = force_b.tolist(), w[:, 1:].tolist(), 0
                for c, bodies in zip(self._clients, self._bodies):
                    for b in bodies:
                        p.applyExternalForce(b, -1, forces[i], zero, p.LINK_FRAME, physicsClientId=c)
                        p.applyExternalTorque(b, -1, torques[i], p.LINK_FRAME, physicsClientId=c)
                        i += 1
                    p.stepSimulation(physicsClientId=c)
                self._read_contacts()
                self._read_state()
        self._steps += 1

    def contacts(self) -> torch.Tensor:
        """``(N,)`` bool: the engine saw a vehicle touch an obstacle during the last step."""
        return self._contact.clone()

    def close(self) -> None:
        """Disconnect every client (also on garbage collection)."""
        for c in self._clients:
            try:
                self.p.disconnect(physicsClientId=c)
            except Exception:  # already gone
                pass
        self._clients = []

    def __del__(self) -> None:
        if getattr(self, "_clients", None):
            self.close()

    # ------------------------------------------------------------------ internals
    def _where(self, env: int) -> tuple[int, int]:
        per = len(self._bodies[0])
        return self._clients[env // per], self._bodies[env // per][env % per]

    def _read_state(self) -> None:
        p, pos, orn, lin, ang = self.p, [], [], [], []
        for c, bodies in zip(self._clients, self._bodies):
            for b in bodies:
                xyz, o = p.getBasePositionAndOrientation(b, physicsClientId=c)
                v, om = p.getBaseVelocity(b, physicsClientId=c)
                pos.append(xyz), orn.append((o[3], o[0], o[1], o[2])), lin.append(v), ang.append(om)
        s, dev = self.state, self.device
        s.pos = torch.tensor(pos, dtype=torch.float32, device=dev)
        s.quat = torch.tensor(orn, dtype=torch.float32, device=dev)
        s.vel = torch.tensor(lin, dtype=torch.float32, device=dev)
        omega_w = torch.tensor(ang, dtype=torch.float32, device=dev)
        self._rot = quat_to_matrix(s.quat)  # (N, 3, 3) body -> world, reused by the next substep
        s.omega = (self._rot.transpose(-1, -2) @ omega_w[:, :, None]).squeeze(-1)

    def _read_contacts(self) -> None:
        for c, env_of in zip(self._clients, self._env_of):
            for pt in self.p.getContactPoints(physicsClientId=c):
                if pt[8] <= 0.0:  # contactDistance: touching or penetrating
                    for body in (pt[1], pt[2]):
                        if body in env_of:
                            self._contact[env_of[body]] = True

    @contextlib.contextmanager
    def _reporting(self):
        """Turn a pybullet error (a dead client) into a :class:`PyBulletError` that says which and when."""
        try:
            yield
        except self.p.error as e:
            dead = [c for c in self._clients if not self.p.isConnected(physicsClientId=c)]
            raise PyBulletError(f"dynamics 'pybullet': client(s) {dead or '?'} died mid-run after "
                                f"{self._steps} control steps ({e})") from e
