"""The range ring: exact distances on hand-computed scenes, body-frame rays, banks of layouts, and the numba kernel
against the depth camera's exact torch ray tests."""

import math

import pytest
import torch

from pafl.geometry import Geometry
from pafl.math3d import quat_from_yaw
from pafl.sensors.ranges import RangeRing, RingConfig
from pafl.worlds.world import geometry_from_lists

ONE_COLUMN = geometry_from_lists([[3.0, 0.0, 0.5, 0.0, 3.0]], [], [])


@pytest.mark.parametrize("backend", ["numba", "torch"])
def test_a_column_ahead_hand_computed(backend):
    ring = RangeRing(ONE_COLUMN, RingConfig(4, (0.0,), 5.0), backend=backend)
    r = ring.measure(torch.tensor([[0.0, 0.0, 1.0]]), torch.tensor([[1.0, 0.0, 0.0, 0.0]]))
    # rays along +x, +y, -x, -y: the column's face at x = 2.5 ahead, nothing within 5 m elsewhere
    torch.testing.assert_close(r[0], torch.tensor([2.5, 5.0, 5.0, 5.0]), atol=2e-3, rtol=0)


def test_rays_turn_with_the_body():
    ring = RangeRing(ONE_COLUMN, RingConfig(4, (0.0,), 5.0))
    yawed = ring.measure(torch.tensor([[0.0, 0.0, 1.0]]), quat_from_yaw(torch.tensor([math.pi / 2])))
    torch.testing.assert_close(yawed[0], torch.tensor([5.0, 5.0, 5.0, 2.5]), atol=1e-5, rtol=0)  # now behind-right


def test_a_forward_fan_sees_only_ahead():
    # 3 rays across 90 deg: -45, 0, +45 deg from body x; the column straight ahead at 2.5 m, one behind unseen
    behind = geometry_from_lists([[3.0, 0.0, 0.5, 0.0, 3.0], [-2.0, 0.0, 0.5, 0.0, 3.0]], [], [])
    cfg = RingConfig(3, (0.0,), 5.0, azimuth_span_deg=90.0)
    c = math.sqrt(0.5)
    torch.testing.assert_close(cfg.rays_b(), torch.tensor([[c, -c, 0.0], [1.0, 0.0, 0.0], [c, c, 0.0]]))
    r = RangeRing(behind, cfg).measure(torch.tensor([[0.0, 0.0, 1.0]]), torch.tensor([[1.0, 0.0, 0.0, 0.0]]))
    torch.testing.assert_close(r[0], torch.tensor([5.0, 2.5, 5.0]), atol=2e-3, rtol=0)
    assert RingConfig(1, (0.0,), azimuth_span_deg=60.0).rays_b().tolist() == [[1.0, 0.0, 0.0]]
    # the default all-round ring is unchanged by the span's existence: 16 rays 22.5 deg apart from body x
    az = torch.atan2(RingConfig().rays_b()[:16, 1], RingConfig().rays_b()[:16, 0])
    torch.testing.assert_close(torch.remainder(az, 2 * math.pi), torch.arange(16) * (2 * math.pi / 16),
                               atol=1e-6, rtol=0)


def test_floor_under_a_tilted_ray():
    floor = geometry_from_lists([], [[0.0, 0.0, -0.05, 10.0, 10.0, 0.05, 0.0]], [])
    ring = RangeRing(floor, RingConfig(1, (-30.0,), 5.0))
    r = ring.measure(torch.tensor([[0.0, 0.0, 1.0]]), torch.tensor([[1.0, 0.0, 0.0, 0.0]]))
    torch.testing.assert_close(r[0, 0], torch.tensor(2.0), atol=1e-5, rtol=0)  # 1 m / sin 30°


def test_bank_numba_matches_sphere_tracing():
    from pafl.registry import WORLDS

    layouts = [WORLDS.build("forest", seed=s, num_columns=80).geometry for s in range(3)]
    bank = Geometry.stack(layouts)
    g = torch.Generator().manual_seed(1)
    pos = torch.rand(300, 3, generator=g) * torch.tensor([16.0, 16.0, 1.6]) - torch.tensor([8.0, 8.0, -0.6])
    lay = torch.randint(0, 3, (300,), generator=g)
    keep = bank.sdf(pos, layout=lay) > 0.2
    pos, lay = pos[keep], lay[keep]
    quat = torch.randn(len(pos), 4, generator=g) * torch.tensor([1.0, 0.15, 0.15, 1.0])
    quat = quat / quat.norm(dim=-1, keepdim=True)
    fast = RangeRing(bank, backend="numba").measure(pos, quat, lay)
    slow = RangeRing(bank, backend="torch").measure(pos, quat, lay)
    torch.testing.assert_close(fast, slow, atol=1e-4, rtol=0)
    alone = RangeRing(layouts[1], backend="numba").measure(pos[lay == 1], quat[lay == 1])
    torch.testing.assert_close(fast[lay == 1], alone)
    assert ((fast > 0) & (fast <= 5.0)).all() and (fast < 5.0).any()


def test_bad_ring():
    with pytest.raises(ValueError, match="elevations_deg"):
        RingConfig(8, (95.0,), 5.0)
    with pytest.raises(ValueError, match="azimuths"):
        RingConfig(0)
    with pytest.raises(ValueError, match="azimuth_span_deg"):
        RingConfig(8, azimuth_span_deg=0.0)
