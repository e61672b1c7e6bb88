"""Guiding-path queries: progress s(p), projection, point/tangent, and the visibility point γ."""

from __future__ import annotations

import pytest
import torch

from pafl.path.guide import GammaConfig, GuidingPath
from pafl.worlds.world import geometry_from_lists
from tests.helpers import shipped_world


@pytest.fixture
def ell() -> GuidingPath:
    """L-shaped polyline: (0,0,1) -> (2,0,1) -> (2,3,1), length 5."""
    v = torch.tensor([[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [2.0, 3.0, 1.0]])
    return GuidingPath(v, torch.tensor([5.0]))


def test_lengths_points_and_tangents(ell):
    assert ell.length == pytest.approx(5.0)
    torch.testing.assert_close(ell.cum, torch.tensor([0.0, 2.0, 5.0]))
    s = torch.tensor([-1.0, 0.0, 1.0, 2.0, 3.5, 5.0, 9.0])
    torch.testing.assert_close(ell.point_at(s), torch.tensor([
        [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0], [2.0, 1.5, 1.0], [2.0, 3.0, 1.0],
        [2.0, 3.0, 1.0]]))
    torch.testing.assert_close(ell.tangent_at(torch.tensor([0.5, 1.99, 2.01, 4.9])),
                               torch.tensor([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]))


def test_project_sideways_offsets(ell):
    p = torch.tensor([[1.0, 0.5, 1.0],  # beside leg 1 at s = 1, 0.5 off
                      [2.4, 1.0, 1.0],  # beside leg 2 at s = 2 + 1, 0.4 off
                      [1.5, 0.0, 1.7],  # above leg 1 at s = 1.5, 0.7 off
                      [2.3, -0.4, 1.0],  # outside the corner: s = 2, hypot(0.3, 0.4)
                      [-1.0, 0.0, 1.0],  # before the start: s = 0, 1 off
                      [2.0, 4.0, 1.0]])  # past the end: s = 5, 1 off
    s, d = ell.project(p)
    torch.testing.assert_close(s, torch.tensor([1.0, 3.0, 1.5, 2.0, 0.0, 5.0]))
    torch.testing.assert_close(d, torch.tensor([0.5, 0.4, 0.7, 0.5, 1.0, 1.0]))


def test_project_window_keeps_progress_local():
    # a hairpin: out along +x at z 1, back along -x at z 2; a point between the two legs
    v = torch.tensor([[0.0, 0.0, 1.0], [10.0, 0.0, 1.0], [10.0, 0.0, 2.0], [0.0, 0.0, 2.0]])
    path = GuidingPath(v, torch.tensor([21.0]))
    p = torch.tensor([[3.0, 0.0, 1.6]])  # closer to the return leg (0.4) than to the way out (0.6)
    s_free, _ = path.project(p)
    assert float(s_free) == pytest.approx(11.0 + 7.0)
    s_local, d_local = path.project(p, torch.tensor([2.5]))  # flying out: only s in [0.5, 6.5] counts
    assert float(s_local) == pytest.approx(3.0) and float(d_local) == pytest.approx(0.6)


def test_progress_grows_along_a_planned_path(guide):
    path = guide("columns", 0)
    s_true = torch.linspace(0.0, path.length, 300)
    p = path.point_at(s_true)
    s, d = path.project(p)
    torch.testing.assert_close(s, s_true, atol=1e-4, rtol=0)
    assert (d < 1e-4).all()
    # flown step by step with the windowed search, s never goes backwards
    s_prev = torch.zeros(1)
    out = []
    for q in p:
        s_prev, _ = path.project(q[None], s_prev)
        out.append(float(s_prev))
    assert all(b >= a - 1e-5 for a, b in zip(out[:-1], out[1:], strict=True))
    assert out[-1] == pytest.approx(path.length, abs=1e-4)


def _near_path(path, geo, n: int, seed: int):
    g = torch.Generator().manual_seed(seed)
    s0 = torch.rand(4 * n, generator=g) * path.length
    p = path.point_at(s0) + (torch.rand(4 * n, 3, generator=g) * 2 - 1) * torch.tensor([0.5, 0.5, 0.3])
    return p[geo.sdf(p) >= 0.15][:n]


def test_gamma_is_the_farthest_visible_candidate(guide):
    w = shipped_world("columns")
    geo, path, cfg = w.geometry, guide("columns", 0), GammaConfig()
    p = _near_path(path, geo, 200, seed=0)
    assert len(p) == 200
    s, _ = path.project(p)
    gs = path.gamma(p, s, geo, cfg)
    assert (gs >= s).all() and (gs <= path.length).all()
    first = (s + cfg.start).clamp(max=path.length)
    not_first = gs > first + 1e-5
    gamma_pt = path.point_at(gs)
    # visible: clear segment p -> γ (the first candidate counts as visible by rule) and within reach
    assert geo.segment_clear(p[not_first], gamma_pt[not_first], cfg.clearance).all()
    assert ((gamma_pt[not_first] - p[not_first]).norm(dim=-1) <= cfg.max_dist + 1e-5).all()
    # every candidate before γ is visible too (the walk stops at the first blocked one)
    for k in range(1, 30):
        cand = (s + cfg.start + k * cfg.step).clamp(max=path.length)
        before = cand < gs - 1e-5
        assert geo.segment_clear(p[before], path.point_at(cand[before]), cfg.clearance).all()
    # farthest: the candidate after γ is blocked, out of reach, or γ is the end of the path
    nxt = (gs + cfg.step).clamp(max=path.length)
    nxt_pt = path.point_at(nxt)
    stops = (~geo.segment_clear(p, nxt_pt, cfg.clearance)) | ((nxt_pt - p).norm(dim=-1) > cfg.max_dist) \
        | (gs >= path.length - 1e-4)
    assert stops.all()
    assert float((gs - s).mean()) > 1.0  # columns are sparse: γ usually sees well ahead


def test_gamma_stops_at_a_column():
    path = GuidingPath(torch.tensor([[0.0, 0.0, 1.0], [10.0, 0.0, 1.0]]), torch.tensor([10.0]))
    geo = geometry_from_lists([[2.0, 0.5, 0.1, 0.0, 2.0]], [], [])  # surface 0.4 m beside the path
    cfg = GammaConfig(clearance=0.15, start=0.25, step=0.2, max_dist=8.0)
    p = torch.tensor([[0.0, 0.0, 1.0], [0.0, 1.0, 1.0]])
    gs = path.gamma(p, torch.zeros(2), geo, cfg)
    # from (0,0,1): nothing in the way, so the last candidate within max_dist, 0.25 + 38 x 0.2
    assert float(gs[0]) == pytest.approx(7.85)
    # from (0,1,1) the line to (x,0,1) passes (2, 0.5) at |2/x - 0.5| / sqrt(1 + 1/x^2):
    # 0.293 for x = 2.45 (clear of 0.1 + 0.15), 0.238 for x = 2.65 (blocked)
    assert float(gs[1]) == pytest.approx(2.45)


def test_gamma_update_converges_to_gamma(guide):
    w = shipped_world("columns")
    geo, path, cfg = w.geometry, guide("columns", 0), GammaConfig()
    p = _near_path(path, geo, 200, seed=1)
    s, _ = path.project(p)
    full = path.gamma(p, s, geo, cfg)
    g = (s + cfg.start).clamp(max=path.length)  # what FlightEnv.reset_envs starts from
    for _ in range(20):
        g = path.gamma_update(p, s, g, geo, cfg)
    torch.testing.assert_close(g, full, atol=1e-4, rtol=0)
    # and it stays there
    torch.testing.assert_close(path.gamma_update(p, s, g, geo, cfg), full, atol=1e-4, rtol=0)


def test_gamma_update_matches_gamma_when_the_first_candidate_is_hidden():
    path = GuidingPath(torch.tensor([[0.0, 0.0, 1.0], [10.0, 0.0, 1.0]]), torch.tensor([10.0]))
    geo = geometry_from_lists([[0.02, 0.06, 0.02, 0.0, 2.0]], [], [])  # a thin pole just off the path
    cfg = GammaConfig()
    p = torch.tensor([[0.0, 0.4, 1.0]])
    s = torch.zeros(1)
    first = path.point_at(s + cfg.start)
    assert not geo.segment_clear(p, first, cfg.clearance)  # only the first candidate is hidden
    assert geo.segment_clear(p, path.point_at(s + cfg.start + cfg.step), cfg.clearance)
    full = path.gamma(p, s, geo, cfg)
    assert float(full) > 4.0
    g = s + cfg.start
    for _ in range(30):
        g = path.gamma_update(p, s, g, geo, cfg)
    torch.testing.assert_close(g, full)


def test_one_path_and_its_stacked_lookup_agree_bit_for_bit(guide):
    """Without ``case`` a query searches the first path's own 1-D cumulative lengths; with ``case`` it gathers
    per-env rows: the same points and tangents, bit for bit (padded segments included), and
    ``point_and_tangent_at`` is both at once."""
    g = torch.Generator().manual_seed(0)
    for order in ((0, 1), (1, 0), (0, 3), (3, 0)):
        paths = [guide("columns", c) for c in order]
        stacked = GuidingPath.stack(paths)
        s = torch.rand(300, 3, generator=g) * (paths[0].length + 2.0) - 1.0  # past both ends too
        case = torch.zeros(300, dtype=torch.long)
        for one in (stacked, paths[0]) if len(paths[0].seg_len) == len(stacked.seg_len) else (stacked,):
            pts, tan = one.point_and_tangent_at(s)
            assert pts.shape == tan.shape == (300, 3, 3)
            assert torch.equal(pts, stacked.point_at(s, case)) and torch.equal(tan, stacked.tangent_at(s, case))
            assert torch.equal(pts, one.point_at(s)) and torch.equal(tan, one.tangent_at(s))
            assert torch.equal(pts[:, 1], one.point_at(s[:, 1].contiguous()))  # shape does not change a value


def test_gamma_step_gives_the_point_of_gamma_update(guide):
    """The point gamma_step returns is point_at of the γ it returns (also where it falls back to s + start)."""
    w = shipped_world("columns")
    geo, cfg = w.geometry, GammaConfig()
    for path, case in ((guide("columns", 0), None),
                       (GuidingPath.stack([guide("columns", 0), guide("columns", 2)]), torch.arange(200) % 2)):
        p = _near_path(path, geo, 200, seed=2)
        s, _ = path.project(p, case=case)
        g = s + 3.0 * torch.rand(200, generator=torch.Generator().manual_seed(3))  # some far, hidden: fall back
        gamma_s, point = path.gamma_step(p, s, g, geo, cfg, case=case)
        assert torch.equal(gamma_s, path.gamma_update(p, s, g, geo, cfg, case=case))
        assert torch.equal(point, path.point_at(gamma_s, case))
        assert bool((gamma_s == torch.minimum(s + cfg.start, path.length_of(case, 200))).any())  # a fallback
