"""Registry: errors that name what is wrong, and a contract test over every dynamics backend."""

from __future__ import annotations

import pytest
import torch

from pafl.dynamics.base import GRAVITY, Dynamics
from pafl.math3d import quat_from_yaw
from pafl.registry import ALL, DYNAMICS, Registry, RegistryError
from tests.helpers import quad_params


@pytest.fixture
def reg() -> Registry:
    r = Registry("widget")

    @r.register("plain")
    def plain(size: int, colour: str = "red"):
        return ("plain", size, colour)

    @r.register("fancy")
    class Fancy:
        def __init__(self, depth: float, *, shiny: bool = False):
            self.depth, self.shiny = depth, shiny

    return r


def test_unknown_name_lists_registered_names(reg):
    with pytest.raises(RegistryError) as e:
        reg.get("plian")
    msg = str(e.value)
    assert "widget" in msg and "'plian'" in msg
    assert "fancy, plain" in msg  # sorted, readable (not KeyError-quoted)


def test_unknown_name_in_shipped_registry_lists_backends():
    with pytest.raises(RegistryError, match="analytic"):
        DYNAMICS.get("no_such_backend")


def test_wrong_param_names_it_and_the_accepted_ones(reg):
    with pytest.raises(RegistryError) as e:
        reg.build("plain", size=1, color="blue")
    msg = str(e.value)
    assert "'color'" in msg and "colour" in msg and "size" in msg


def test_missing_param_names_it(reg):
    with pytest.raises(RegistryError, match=r"missing parameter\(s\) \['size'\]"):
        reg.build("plain", colour="blue")
    with pytest.raises(RegistryError, match="depth"):
        reg.build("fancy", shiny=True)


def test_provided_names_count_as_given(reg):
    reg.check_params("plain", {}, provided=("size",))
    with pytest.raises(RegistryError) as e:
        reg.check_params("plain", {"bogus": 1}, provided=("size",))
    assert "size" not in str(e.value).split("takes:")[1]  # the caller's own argument is not offered


def test_duplicate_registration_fails(reg):
    with pytest.raises(RegistryError, match="'plain' is registered twice"):
        @reg.register("plain")
        def other(size: int):
            return size


def test_reregistering_the_same_object_is_harmless(reg):
    fn = reg.get("plain")
    reg.register("plain")(fn)
    assert reg.get("plain") is fn


def test_build_passes_params(reg):
    assert reg.build("plain", size=3) == ("plain", 3, "red")
    assert reg.build("plain", size=3, colour="green") == ("plain", 3, "green")
    f = reg.build("fancy", depth=2.5, shiny=True)
    assert (f.depth, f.shiny) == (2.5, True)


def test_names_contains_iter_parameters(reg):
    assert reg.names() == ["fancy", "plain"] == list(reg)
    assert "plain" in reg and "nope" not in reg
    assert reg.parameters("plain")["colour"] == "red"


def test_all_registries_are_populated_where_the_package_registers():
    import pafl.curricula  # noqa: F401
    import pafl.rewards  # noqa: F401
    import pafl.worlds.forest  # noqa: F401

    assert "analytic" in ALL["dynamics"]
    assert {"progress", "perception_aware", "obstacle"} <= set(ALL["reward term"].names())
    assert {"none", "path_starts"} <= set(ALL["curriculum"].names())
    assert {"map", "forest"} <= set(ALL["world"].names())


# ---------------------------------------------------------------------- dynamics contract
@pytest.mark.parametrize("name", DYNAMICS.names())
def test_dynamics_contract(name):
    n = 6
    quad = quad_params(drag=0.0)
    dyn = DYNAMICS.build(name, quad=quad, num_envs=n, device="cpu")
    assert isinstance(dyn, Dynamics)
    st = dyn.state
    shapes = {"pos": (n, 3), "vel": (n, 3), "quat": (n, 4), "omega": (n, 3), "motor": (n, 4)}
    for key, shape in shapes.items():
        t = getattr(st, key)
        assert t.shape == shape and t.dtype == torch.float32, key

    ids = torch.tensor([1, 4])
    pos = torch.tensor([[1.0, 2.0, 3.0], [-1.0, 0.5, 2.0]])
    before = st.clone()
    dyn.reset(ids, pos, 2.0 * quat_from_yaw(torch.tensor([0.3, -1.0])))  # not unit: reset normalises
    st = dyn.state
    for key, shape in shapes.items():
        t = getattr(st, key)
        assert t.shape == shape and t.dtype == torch.float32 and torch.isfinite(t).all(), key
    torch.testing.assert_close(st.pos[ids], pos)
    torch.testing.assert_close(st.quat[ids].norm(dim=-1), torch.ones(2))
    torch.testing.assert_close(st.motor[ids], torch.full((2, 4), quad.hover_thrust / 4))
    assert (st.vel[ids] == 0).all() and (st.omega[ids] == 0).all()
    others = torch.tensor([0, 2, 3, 5])
    torch.testing.assert_close(st.pos[others], before.pos[others])  # untouched by a partial reset

    all_ids = torch.arange(n)
    dyn.reset(all_ids, torch.tensor([0.0, 0.0, 5.0]).expand(n, 3), quat_from_yaw(torch.zeros(n)))
    # hover: 10 control steps stay put
    thrust, rates = dyn.action_to_ctbr(dyn.hover_action(n))
    assert thrust.shape == (n,) and rates.shape == (n, 3)
    for _ in range(10):
        dyn.step(thrust, rates)
    assert (dyn.state.pos - torch.tensor([0.0, 0.0, 5.0])).abs().max() < 1e-3
    assert dyn.state.quat.shape == (n, 4) and dyn.state.motor.shape == (n, 4)
    # free fall: motors off, zero thrust, one control step -> v_z = -g dt
    dyn.reset(all_ids, torch.tensor([0.0, 0.0, 5.0]).expand(n, 3), quat_from_yaw(torch.zeros(n)))
    dyn.state.motor[:] = 0.0
    dyn.step(torch.zeros(n), torch.zeros(n, 3))
    torch.testing.assert_close(dyn.state.vel[:, 2], torch.full((n,), -GRAVITY * dyn.dt), atol=1e-5, rtol=0)
    torch.testing.assert_close(dyn.state.pos[:, 2], torch.full((n,), 5.0 - 0.5 * GRAVITY * dyn.dt**2),
                               atol=1e-5, rtol=0)
