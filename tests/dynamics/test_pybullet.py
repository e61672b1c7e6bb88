"""PyBullet backend specifics: engine contact with every primitive, no vehicle-vehicle collisions,
several clients equal one, unrepresentable shapes and dead clients reported, and the env switch."""

from __future__ import annotations

import copy
import dataclasses
import time

import pytest
import torch

from pafl.experiment import build_env
from pafl.geometry import Geometry
from pafl.math3d import quat_from_yaw
from pafl.worlds.world import geometry_from_lists
from tests.helpers import composed, quad_params

pytest.importorskip("pybullet")
pytestmark = pytest.mark.pybullet

from pafl.dynamics.pybullet_backend import PyBulletDynamics, PyBulletError  # noqa: E402

LEVEL = torch.tensor([1.0, 0.0, 0.0, 0.0])


def _dyn(n: int, geometry: Geometry | None = None, **kw) -> PyBulletDynamics:
    dyn = PyBulletDynamics(quad_params(drag=0.0), n, **kw)
    if geometry is not None:
        dyn.load_obstacles(geometry)
    return dyn


def _coast(dyn: PyBulletDynamics, steps: int) -> torch.Tensor:
    """Hover thrust for ``steps`` control steps; ``(N,)`` bool: ever in engine contact."""
    hit = torch.zeros(dyn.num_envs, dtype=torch.bool)
    thrust, rates = dyn.action_to_ctbr(dyn.hover_action(dyn.num_envs))
    for _ in range(steps):
        dyn.step(thrust, rates)
        hit |= dyn.contacts()
    return hit


def test_engine_contact_with_each_primitive():
    # a column at x=2, a yawed box at y=3, a gate (annulus, normal along x) at y=-3, z=1 (hole r 0.5)
    geo = geometry_from_lists([[2.0, 0.0, 0.1, 0.0, 3.0]], [[0.0, 3.0, 1.0, 0.5, 0.5, 0.5, 0.3]],
                              [[0.0, -3.0, 1.0, 0.0, 0.5, 0.7, 0.05]])
    dyn = _dyn(5, geo)
    start = torch.tensor([[0.0, 0.0, 1.0], [0.0, 1.5, 1.0], [-1.5, -3.0, 1.0], [-1.5, -3.0, 1.6], [0.0, -6.0, 1.0]])
    vel = torch.tensor([[5.0, 0, 0], [0, 5.0, 0], [5.0, 0, 0], [5.0, 0, 0], [5.0, 0, 0]])
    dyn.reset(torch.arange(5), start, LEVEL.expand(5, 4), vel=vel)
    hit = _coast(dyn, 20)  # 0.4 s, 2 m
    # column, box, through the hole (clear), into the ring (z 1.6: r_in 0.5 < 0.6 < r_out 0.7), open space
    assert hit.tolist() == [True, True, False, True, False]


def test_column_contact_at_the_collision_radius():
    dyn = _dyn(1, geometry_from_lists([[2.0, 0.0, 0.1, 0.0, 3.0]], [], []))
    dyn.reset(torch.arange(1), torch.tensor([[0.0, 0.0, 1.0]]), LEVEL[None], vel=torch.tensor([[1.0, 0.0, 0.0]]))
    thrust, rates = dyn.action_to_ctbr(dyn.hover_action(1))
    while not dyn.contacts().any():
        dyn.step(thrust, rates)
        assert dyn.state.pos[0, 0] < 2.0
    # first contact within one substep (5 mm at 1 m/s) of surface - radius = 2 - 0.1 - 0.15
    assert abs(float(dyn.state.pos[0, 0]) - 1.75) < 0.01
    dyn.reset(torch.arange(1), torch.tensor([[0.0, 0.0, 1.0]]), LEVEL[None])
    assert not dyn.contacts().any()  # a reset clears it


def test_vehicles_do_not_collide_with_each_other():
    dyn = _dyn(2)
    pos = torch.tensor([[0.0, 0.0, 5.0], [0.1, 0.0, 5.0]])  # spheres of 0.15 m overlap
    dyn.reset(torch.arange(2), pos, LEVEL.expand(2, 4))
    assert not _coast(dyn, 10).any()
    assert (dyn.state.pos - pos).norm(dim=-1).max() < 1e-3  # nobody was pushed


def test_several_clients_fly_like_one():
    g = torch.Generator().manual_seed(0)
    actions = [0.3 * torch.randn(4, 4, generator=g) for _ in range(20)]
    states = []
    for per in (0, 1, 3):
        dyn = _dyn(4, bodies_per_client=per)
        assert len(dyn._clients) == {0: 1, 1: 4, 3: 2}[per]
        dyn.reset(torch.arange(4), torch.tensor([0.0, 0.0, 5.0]).expand(4, 3), quat_from_yaw(torch.arange(4.0)))
        for a in actions:
            dyn.step(*dyn.action_to_ctbr(dyn.hover_action(4) + a))
        states.append(dyn.state.pos.clone())
    torch.testing.assert_close(states[1], states[0], atol=1e-5, rtol=0)
    torch.testing.assert_close(states[2], states[0], atol=1e-5, rtol=0)


@dataclasses.dataclass
class _GeometryWithSpheres(Geometry):
    spheres: torch.Tensor = dataclasses.field(default_factory=lambda: torch.zeros(0, 4))


def test_unrepresentable_shape_is_named():
    empty = Geometry.empty()
    geo = _GeometryWithSpheres(*(getattr(empty, f) for f in ("cylinders", "box_center", "box_half", "box_yaw",
                                                             "annuli")), spheres=torch.tensor([[0.0, 0.0, 1.0, 0.5]]))
    with pytest.raises(PyBulletError, match="cannot represent obstacle shape.*'spheres'"):
        _dyn(1, geo)
    _dyn(1, _GeometryWithSpheres(*(getattr(empty, f) for f in ("cylinders", "box_center", "box_half", "box_yaw",
                                                                  "annuli"))))  # none of them: fine


def test_dead_client_is_reported_not_hung_on():
    dyn = _dyn(3, bodies_per_client=2)
    thrust, rates = dyn.action_to_ctbr(dyn.hover_action(3))
    dyn.step(thrust, rates)
    dead = dyn._clients[1]
    dyn.p.disconnect(physicsClientId=dead)
    t0 = time.perf_counter()
    with pytest.raises(PyBulletError, match=rf"client\(s\) \[{dead}\] died mid-run after 1 control steps"):
        dyn.step(thrust, rates)
    assert time.perf_counter() - t0 < 15.0  # answered at once (ms), not after a client-side time-out; loose for load
    with pytest.raises(PyBulletError, match="died mid-run"):
        dyn.reset(torch.arange(3), torch.zeros(3, 3), LEVEL.expand(3, 4))


def test_bad_parameters():
    with pytest.raises(ValueError, match="collision_radius"):
        _dyn(1, collision_radius=0.0)


# ---------------------------------------------------------------------- the env switch
@pytest.fixture(scope="module")
def envs():
    cfg = composed()
    return {name: build_env(copy.deepcopy(cfg), num_envs=4, dynamics_name=name) for name in ("analytic", "pybullet")}


def test_dynamics_switch_gives_the_same_task(envs):
    a, b = envs["analytic"], envs["pybullet"]
    assert isinstance(b.dyn, PyBulletDynamics) and b.num_obs == a.num_obs
    oa, ob = a.reset()[0]["teacher"], b.reset()[0]["teacher"]
    torch.testing.assert_close(oa, ob)  # same seed: same starts, same observation layout
    for _ in range(10):
        oa, ra, da, _ = a.step(a.dyn.hover_action(4))
        ob, rb, db, _ = b.step(b.dyn.hover_action(4))
    torch.testing.assert_close(ob["teacher"], oa["teacher"], atol=2e-3, rtol=0)
    torch.testing.assert_close(rb, ra, atol=1e-3, rtol=0)
    assert torch.equal(da, db)


def test_engine_contact_ends_the_episode(envs):
    env = envs["pybullet"]
    env.reset()
    col = env.world.geometry.cylinders[0]  # fly at 4 m/s into the first column, from 1 m away
    pos = torch.tensor([float(col[0]) - 1.0, float(col[1]), 1.3]).expand(4, 3)
    clearance, env.cfg.clearance = env.cfg.clearance, 0.0  # geometry contact only at the surface itself
    try:
        env.dyn.reset(torch.arange(4), pos, LEVEL.expand(4, 4), vel=torch.tensor([4.0, 0.0, 0.0]).expand(4, 3))
        env._sdf_pos[:] = env.world.geometry.sdf(pos)
        for _ in range(15):
            _, _, done, extras = env.step(env.dyn.hover_action(4))
            if done.all():
                break
    finally:
        env.cfg.clearance = clearance
    assert done.all() and (extras["episode"]["Episode/crash"] == 1).all()
    # ended by the engine: the 0.15 m sphere touched the column, one control step (8 cm) at most before
    gap = float(col[0]) - env.terminal_pos[:, 0] - float(col[2])
    assert ((gap > 0.15 - 0.09) & (gap < 0.15 + 0.01)).all()
