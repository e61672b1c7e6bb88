"""path.via: the guiding path passes given points in order before the first target (a route through chosen doors,
where the sampled roadmap's shortest path takes another). Hand-checked on Office, whose doors are named in its map."""

from __future__ import annotations

import copy
import hashlib
import json
from dataclasses import asdict

import pytest
import torch

from pafl.cli.evaluate import path_changes
from pafl.cli.paths import setting_overrides
from pafl.experiment import build_env, build_world, validate
from pafl.path import PathError, plan_path
from pafl.path.prm import CACHE_VERSION, PRMConfig, cached_path
from pafl.validation import ConfigValueError
from tests.helpers import composed, prm_config

D1, D5 = (-3.0, -5.4, 1.3), (4.0, -2.85, 1.3)  # door centres of the Office map (pafl/worlds/maps/office.yaml)


@pytest.fixture(scope="module")
def office():
    return build_world(composed("world=office"), "cpu")


def _passes(path, point, tol=1e-5):
    return bool(((path.vertices - torch.tensor(point)).norm(dim=-1) < tol).any())


def _index(path, point):
    return int(((path.vertices - torch.tensor(point)).norm(dim=-1)).argmin())


def test_the_path_passes_the_via_points_in_order_and_targets_only_the_goal(office):
    """Case 3 (west room -> south-east room): the default route crosses wall_a at D2 (y 4.0..5.4), away from D1;
    through D1 and D5 it is shorter (17.8 m against 21.4 m), straight between the doors (both are clear), and
    target_s still holds one entry, the goal's, at the full length."""
    cfg = prm_config("office", 3)
    default, _ = plan_path(office, office.case(3), cfg)
    via, _ = plan_path(office, office.case(3), PRMConfig(**{**cfg.__dict__, "via": [list(D1), list(D5)]}))
    assert not _passes(default, D1)
    assert _passes(via, D1) and _passes(via, D5) and _index(via, D1) < _index(via, D5)
    assert via.length < default.length - 3.0
    assert via.target_s.shape == (1,) and float(via.target_s[0]) == pytest.approx(float(via.length), rel=1e-5)
    i, j = _index(via, D1), _index(via, D5)
    assert j == i + 1  # D1 -> D5 is one clear segment
    clear = office.geometry.segment_clear(torch.tensor([D1]), torch.tensor([D5]), cfg.clearance)
    assert bool(clear[0])


def test_via_points_change_the_cache_key_and_none_keeps_the_old_one(office, tmp_path):
    case, cfg = office.case(3), prm_config("office", 3)
    a = cached_path(office, case, cfg, str(tmp_path))
    b = cached_path(office, case, PRMConfig(**{**cfg.__dict__, "via": (D1,)}), str(tmp_path))
    assert len(list((tmp_path / "paths").iterdir())) == 2 and not a.vertices.equal(b.vertices)
    legacy = {k: v for k, v in asdict(cfg).items() if k != "via"}  # the key's fields before via existed
    h = hashlib.sha256(office.geometry.digest().encode())
    key = [CACHE_VERSION, asdict(case), legacy, office.bounds_min, office.bounds_max]
    h.update(json.dumps(key, default=str).encode())
    assert (tmp_path / "paths" / f"office-case3-{h.hexdigest()[:16]}.pt").is_file()  # caches from before stay valid
    assert PRMConfig(via=[[-3, -5.4, 1.3]]).via == ((-3.0, -5.4, 1.3),)  # YAML lists become hashable tuples
    with pytest.raises(ValueError, match=r"path\.via=\[\[1, 2\]\]: give \[x, y, z\] points"):
        PRMConfig(via=[[1, 2]])


@pytest.mark.parametrize(("via", "match"), [
    ([(0.5, -1.0, 1.0)], r"office/case3: the via point 0 \[0.5, -1.0, 1.0\] is -0.200 m from an obstacle, less than "
                          r"the planning clearance 0.35 m"),  # inside the bookshelf
    ([D1, (12.0, 0.0, 1.3)], r"the via point 1 \[12.0, 0.0, 1.3\] lies outside the world's bounds"),
])
def test_a_via_point_in_an_obstacle_or_outside_the_world_is_named(office, via, match):
    with pytest.raises(PathError, match=match):
        plan_path(office, office.case(3), PRMConfig(clearance=0.35, via=via))


@pytest.mark.parametrize(("override", "match"), [
    ("path.via=[[1.0, 2.0]]", r"path\.via=\[\[1\.0, 2\.0\]\]: a list of \[x, y, z\] points"),
    ("path.per_case={3: {via: [[1.0, 2.0, x]]}}", r"path\.per_case\.3\.via=.*: a list of \[x, y, z\] points"),
])
def test_a_malformed_via_is_named_before_training(override, match):
    with pytest.raises(ConfigValueError, match=match):
        validate(composed("world=office", "env.cases=all", override))


def test_per_case_via_reaches_the_env_and_the_teacher_warning_sees_it():
    per_case = f"path.per_case={{3: {{via: [{list(D1)}, {list(D5)}]}}}}"
    env = build_env(composed("world=office", "env.cases=[2,3]", per_case), num_envs=2)
    assert _passes(env.path.paths[1], D1) and not _passes(env.path.paths[0], D1)
    trained = copy.deepcopy(composed("world=office"))
    old = copy.deepcopy(trained)
    del old["path"]["via"]  # a run from before the key existed
    assert path_changes(old, trained) == []
    flown = copy.deepcopy(trained)
    flown["path"]["via"] = [list(D1)]
    assert path_changes(trained, flown) == [f"path.via: None -> [{list(D1)}]"]  # an empty via is none


def test_pafl_paths_keeps_a_bracketed_value_whole():
    assert setting_overrides("via=[[-3.0, -5.4, 1.3], [4.0, -2.85, 1.3]],seed=1") == [
        "path.via=[[-3.0, -5.4, 1.3], [4.0, -2.85, 1.3]]", "path.seed=1"]
    assert setting_overrides("per_case={3: {via: [[1, 2, 1.3]]}}") == ["path.per_case={3: {via: [[1, 2, 1.3]]}}"]
