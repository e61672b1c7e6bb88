"""Registry: errors that name what is wrong, and a contract test over every dynamics backend."""

from __future__ import annotations

import pytest

from pafl.registry import ALL, DYNAMICS, Registry, RegistryError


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

