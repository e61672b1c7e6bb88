"""One contract per registry, mujoco_playground-style: every registered guard, curriculum, case sampler, sensor,
encoder, student, distiller, world, policy, controller and logger (plugins' entries included) is built from its YAML
(``configs/<group>/*.yaml``; an entry that no YAML names, e.g. a plugin's: from its defaults) through the one
builder, :meth:`pafl.registry.Registry.build_section`, and exercised at tiny sizes. Dynamics backends and reward
terms have theirs in ``tests/dynamics/test_contract.py`` and ``tests/rewards/test_terms.py``."""

from __future__ import annotations

import copy
import importlib
import math

import pytest
import torch
import yaml
from tensordict import TensorDict

from pafl.classical.controller import Reference
from pafl.dynamics import QuadParams
from pafl.dynamics.base import GRAVITY
from pafl.math3d import quat_from_yaw, yaw_of
from pafl.registry import (
    CASE_SAMPLERS,
    CONTROLLERS,
    CURRICULA,
    DISTILLERS,
    DYNAMICS,
    ENCODERS,
    GENERATORS,
    GUARDS,
    LOGGERS,
    OBSERVATIONS,
    POLICIES,
    SENSORS,
    STUDENTS,
    WORLDS,
    Registry,
)
from pafl.vision.autoencoder import frozen_encoder
from pafl.vision.pipeline import PIPELINE_KEYS
from pafl.vision.student import STATE_DIM
from tests.helpers import CONFIGS, composed, quad_params, shipped_world

N = 4
H, W = 12, 16  # tiny images


def sections(group: str, registry: Registry, key: str = "name") -> list:
    """A ``pytest.param`` per YAML of ``configs/<group>/`` that names an entry of ``registry`` (a global-package
    file: its ``<group>`` part), then ``{key: name}`` for every entry no YAML names."""
    out, named = [], set()
    for f in sorted((CONFIGS / group).glob("*.yaml")):
        data = yaml.safe_load(f.read_text()) or {}
        if key not in data and isinstance(data.get(group), dict):
            data = data[group]
        if data.get(key) in registry:
            out.append(pytest.param(data, id=f"{group}/{f.stem}"))
            named.add(data[key])
    out += [pytest.param({key: n}, id=f"{registry.kind}:{n}") for n in registry.names() if n not in named]
    return out


def _hover_state(n: int = N, z: float = 2.0):
    """An analytic backend's state: ``n`` vehicles level at rest at the Columns case-0 start, ``z`` m up."""
    world = shipped_world("columns")
    dyn = DYNAMICS.build("analytic", quad=quad_params(), num_envs=n, device="cpu")
    start = torch.tensor(world.cases[0].start).expand(n, 3).clone()
    start[:, 2] = z
    dyn.reset(torch.arange(n), start, quat_from_yaw(torch.zeros(n)))
    return world, dyn


@pytest.mark.parametrize("section", sections("guard", GUARDS))
def test_guard_contract(section):
    """Shapes; a guard that is enabled takes over an inverted vehicle and commands actions in [-1, 1]; one that is
    not passes the policy's action through; reset hands the envs back."""
    world, dyn = _hover_state()
    guard = GUARDS.build_section(section, "guard", quad=quad_params(), world=world, num_envs=N, device="cpu")
    action = dyn.hover_action(N)
    out, mask = guard(dyn.state, action)
    assert out.shape == (N, 4) and mask.shape == (N,) and mask.dtype == torch.bool
    dyn.state.quat[:] = torch.tensor([0.0, 1.0, 0.0, 0.0])  # upside down
    out, mask = guard(dyn.state, action)
    assert bool(mask.all()) == guard.enabled and torch.isfinite(out).all() and out.abs().max() <= 1.0
    if not guard.enabled:
        torch.testing.assert_close(out, action)
    guard.reset(torch.arange(N))
    assert not guard.active.any()


@pytest.mark.parametrize("section", sections("curriculum", CURRICULA))
def test_curriculum_contract(section):
    """Starts along the path: a bool mask and a fraction in [0, 1] per env, single- and multi-case; outcomes taken;
    logged state is floats; state_dict round-trips."""
    cur = CURRICULA.build_section(section, "curriculum")
    g = torch.Generator().manual_seed(0)
    mask, frac = cur.along_path(64, g, torch.device("cpu"))
    assert mask.shape == frac.shape == (64,) and mask.dtype == torch.bool
    assert ((frac >= 0) & (frac <= 1)).all()
    cur.update(torch.ones(16, dtype=torch.bool))
    multi = CURRICULA.build_section(section, "curriculum")
    multi.setup(3)
    slot = torch.arange(64) % 3
    mask, frac = multi.along_path(64, g, torch.device("cpu"), slot)
    assert mask.shape == (64,) and ((frac >= 0) & (frac <= 1)).all()
    multi.update(torch.ones(64, dtype=torch.bool), slot)
    assert all(isinstance(k, str) and math.isfinite(v) for k, v in multi.state().items())
    again = CURRICULA.build_section(section, "curriculum")
    again.setup(3)
    again.load_state_dict(multi.state_dict())
    assert again.state() == multi.state()


def test_case_samplers_are_named_in_the_root_config():
    assert composed()["env"]["case_sampler"]["name"] in CASE_SAMPLERS


@pytest.mark.parametrize("section", [pytest.param({"name": n}, id=n) for n in CASE_SAMPLERS.names()])
def test_case_sampler_contract(section):
    """Draws case slots in [0, num_cases) for every env, takes outcomes, and round-trips its state."""
    sampler = CASE_SAMPLERS.build_section(section, "env.case_sampler")
    sampler.setup(3, torch.device("cpu"))
    slot = sampler.sample(300, torch.Generator().manual_seed(0), torch.device("cpu"))
    assert slot.shape == (300,) and not slot.is_floating_point() and slot.min() >= 0 and slot.max() < 3
    assert set(slot.tolist()) == {0, 1, 2}
    sampler.update(slot, slot == 0)
    assert all(math.isfinite(v) for v in sampler.state().values())
    again = CASE_SAMPLERS.build_section(section, "env.case_sampler")
    again.setup(3, torch.device("cpu"))
    again.load_state_dict(sampler.state_dict())
    assert again.state() == sampler.state()


def _tiny_camera(section: dict) -> dict:
    s = dict(section)
    if "camera" in s:
        s["camera"] = {**s["camera"], "width": W, "height": H}
    return s


@pytest.mark.parametrize("section", sections("sensor", SENSORS))
def test_sensor_contract(section):
    """``none`` builds nothing; a camera renders ``(N, H, W)`` z-depth in [0, max_range], nearer than max_range
    somewhere among the Columns obstacles."""
    world, dyn = _hover_state()
    sensor = SENSORS.build_section(_tiny_camera(section), "sensor", geometry=world.geometry)
    if section["name"] == "none":
        assert sensor is None
        return
    depth = sensor.render(dyn.state.pos, dyn.state.quat)
    assert depth.shape == (N, *sensor.shape) and depth.dtype == torch.float32
    assert torch.isfinite(depth).all() and depth.min() >= 0 and depth.max() <= sensor.cam.max_range
    assert (depth < sensor.cam.max_range).any()


def _encoder(section: dict):
    return ENCODERS.build_section({k: v for k, v in section.items() if k != "train"}, "encoder", height=H, width=W)


@pytest.mark.parametrize("section", sections("encoder", ENCODERS))
def test_encoder_contract(section):
    """An autoencoder maps ``(B, 1, H, W)`` images in [0, 1] to ``(B, latent_dim)`` and back, with a finite loss that
    has gradients where it has weights (one without, e.g. min_grid, is left as built)."""
    model = _encoder(section)
    if section["name"] == "none":
        assert model is None
        return
    x = torch.rand(3, 1, H, W)
    assert model.encoder(x).shape == (3, model.latent_dim)
    y = model(x)
    assert y.shape == x.shape and ((y >= 0) & (y <= 1)).all()
    loss = model.loss(x)
    assert torch.isfinite(loss)
    if list(model.parameters()):
        loss.backward()
        assert any(p.grad is not None for p in model.parameters())


@pytest.mark.parametrize("section", sections("student", STUDENTS))
def test_student_contract(section):
    """A student flies ``obs -> (N, 4)`` finite actions from depth and its state, twice in a row (a recurrent one
    carries its hidden state) and after a reset."""
    ae = _encoder(yaml.safe_load((CONFIGS / "encoder" / "paper_ae.yaml").read_text()))
    params = {k: v for k, v in section.items() if k == "name" or k not in PIPELINE_KEYS}
    student = STUDENTS.build_section(params, "student", encoder=frozen_encoder(ae), latent_dim=ae.latent_dim,
                                     max_range=10.0)
    if section["name"] == "none":
        assert student is None
        return
    actor = student.actor()
    obs = TensorDict({"depth": 10.0 * torch.rand(N, 1, H, W), "student": torch.randn(N, STATE_DIM)}, batch_size=[N])
    for _ in range(2):
        a = actor(obs)
        assert a.shape == (N, 4) and torch.isfinite(a).all()
    actor.reset(torch.tensor([True, False, False, True]))
    assert actor(obs).shape == (N, 4)


@pytest.mark.parametrize("section", sections("distill", DISTILLERS))
def test_distiller_contract(section):
    """Every YAML's keys fit its distiller's signature; what is built runs a distillation (``run(ctx)``)."""
    d = DISTILLERS.build_section(section, "distill")
    assert d is None if section["name"] == "none" else callable(d.run)


@pytest.mark.parametrize("section", sections("world", WORLDS))
def test_world_contract(section):
    """Bounds, cases with starts and goals inside them and clear of obstacles, and a batched signed distance (a drawn
    world: a bank of its first 2 layouts, each case checked against its own layout)."""
    if section.get("name") == "drawn":
        section = {**section, "splits": {"train": [0, 2], "val": [100, 1], "test": [200, 1]}}
    world = WORLDS.build_section(section, "world", device="cpu")
    lo, hi = torch.tensor(world.bounds_min), torch.tensor(world.bounds_max)
    assert (hi > lo).all() and world.cases and world.episode_time_s > 0
    case_layout = getattr(world, "case_layout", [0] * len(world.cases))
    per_layout = world.geometry.num_layouts > 1
    for case, lay in zip(world.cases, case_layout):
        ends = torch.tensor([case.start, case.goal])
        assert ((ends >= lo) & (ends <= hi)).all(), case.name
        assert (world.geometry.sdf(ends, layout=torch.tensor([lay, lay]) if per_layout else None) > 0).all(), case.name
    pts = lo + (hi - lo) * torch.rand(64, 3, generator=torch.Generator().manual_seed(0))
    d = world.geometry.sdf(pts, layout=torch.zeros(64, dtype=torch.long) if per_layout else None)
    assert d.shape == (64,) and torch.isfinite(d).all()


@pytest.mark.parametrize("section", sections("policy", POLICIES))
def test_policy_contract(section):
    """A non-learned policy flies an evaluation env: ``obs -> (N, 4)`` actions in [-1, 1]."""
    from pafl.eval.flights import evaluation_env

    cfg = composed("policy=classical", "logger=none")
    env = evaluation_env(cfg, 0, 2)
    policy = POLICIES.build_section(section, "policy", env=env, quad=QuadParams.from_dict(dict(cfg["quad"])))
    a = policy(env.get_observations())
    assert a.shape == (2, 4) and torch.isfinite(a).all() and a.abs().max() <= 1.0


def _controller_sections() -> list:
    data = yaml.safe_load((CONFIGS / "policy" / "classical.yaml").read_text())
    named = [pytest.param(data["controller"], id="policy/classical.controller")]
    return named + [pytest.param({"name": n}, id=n) for n in CONTROLLERS.names() if n != data["controller"]["name"]]


@pytest.mark.parametrize("section", _controller_sections())
def test_controller_contract(section):
    """At rest on its reference a tracking controller asks the hover thrust m g and zero body rates."""
    quad = quad_params()
    ctrl = CONTROLLERS.build_section(section, "policy.controller", quad=quad, device="cpu")
    _, dyn = _hover_state()
    st = dyn.state
    zeros = torch.zeros(N, 3)
    thrust, rates = ctrl(st, Reference(pos=st.pos.clone(), vel=zeros, acc=zeros, yaw=yaw_of(st.quat)))
    torch.testing.assert_close(thrust, torch.full((N,), quad.mass * GRAVITY), atol=1e-2 * quad.mass, rtol=0)
    torch.testing.assert_close(rates, zeros, atol=1e-5, rtol=0)


@pytest.mark.parametrize("section", sections("logger", LOGGERS, key="type"))
def test_logger_contract(section, tmp_path):
    """Each logger gives rsl-rl's ``cfg["logger"]``: its own name, or a writer class that rsl-rl can import; the
    ``none`` writer takes scalars and writes nothing."""
    out = LOGGERS.build_section(section, "logger", key="type")
    if isinstance(out, str):
        assert out in ("tensorboard", "wandb", "neptune")
        return
    module, name = out["class_name"].split(":")
    writer = getattr(importlib.import_module(module), name)
    assert all(callable(getattr(writer, m, None)) for m in ("add_scalar", "flush", "close"))
    if section["type"] == "none":
        w = writer(str(tmp_path))
        w.add_scalar("x", 1.0, 0)
        w.close()
        assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", [n for n in GENERATORS.names() if not n.startswith("_test")])
def test_world_generator_contract(name):
    """A layout family draws a world per seed, the same for the same seed, its cases inside the bounds and clear of
    its obstacles (or raises NoRoom, which a bank draws again)."""
    import numpy as np

    from pafl.worlds.families import NoRoom

    drawn = 0
    for seed in range(3):
        try:
            world = GENERATORS.get(name)(np.random.default_rng([seed, 0]))
        except NoRoom:
            continue
        drawn += 1
        again = GENERATORS.get(name)(np.random.default_rng([seed, 0]))
        assert world.geometry.digest() == again.geometry.digest()
        lo, hi = torch.tensor(world.bounds_min), torch.tensor(world.bounds_max)
        assert world.cases and world.episode_time_s > 0
        for case in world.cases:
            ends = torch.tensor([case.start, case.goal])
            assert ((ends >= lo) & (ends <= hi)).all() and (world.geometry.sdf(ends) > 0).all(), case.name
    assert drawn, f"{name}: no seed of 0..2 drew a layout"


@pytest.mark.parametrize("name", OBSERVATIONS.names())
def test_observation_contract(name):
    """An observation set fills ``(N, num_obs)`` with finite numbers on a map and on a bank of drawn layouts."""
    from pafl.experiment import build_env

    for world in (("world=columns",), ("world=drawn_forest", "world.splits.train=[0,2]")):
        cfg = copy.deepcopy(composed(*world, "env.cases=all", f"env.observation={{name: {name}}}"))
        env = build_env(cfg, num_envs=4)
        obs = env.get_observations()["teacher"]
        assert obs.shape == (4, env.num_obs) and torch.isfinite(obs).all()
