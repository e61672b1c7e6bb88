"""The GIF of one evaluated flight: top view with the world for every policy, the depth camera beside it when the
evaluation env has a camera (a vision student's)."""

from __future__ import annotations

import torch
from PIL import Image

from pafl.eval.evaluate import _flight_video, eval_metrics
from pafl.eval.flights import CaseResult, fly_case
from tests.helpers import composed


def _gif(tmp_path, camera: bool):
    from pafl.experiment import build_env
    from pafl.vision.data import attach_camera

    cfg = composed("experiment=vision_smoke") if camera else composed("logger=none")
    env = build_env(cfg, num_envs=2, case=0)
    env.max_episode_length = 20  # a 0.4 s flight is enough to draw
    if camera:
        attach_camera(env, cfg)
    assert (env.sensor is not None) == camera
    climb = env.dyn.hover_action(2) + torch.tensor([0.3, 0.0, 0.2, 0.2])  # climbs, pitches: every frame differs
    res = CaseResult(env.world.name, 0, env.world.case(0).name, fly_case(env, lambda obs: climb))
    assert res.flights[0].quat.shape == res.flights[0].pos.shape[:1] + (4,)
    path = env.path
    return Image.open(_flight_video(env, 0, res, path, tmp_path / f"f{camera}.gif", "test"))


def test_a_flight_gif_has_the_top_view_and_for_a_camera_the_depth_beside_it(tmp_path):
    top, both = _gif(tmp_path, camera=False), _gif(tmp_path, camera=True)
    for gif in (top, both):  # every step of the 20-step flight and its start, at FPS (GIF merges equal frames)
        assert gif.n_frames > 1 and 21 * 50 <= _duration_ms(gif) <= 21 * 80
    assert both.n_frames == 21  # the camera's view changes every step
    assert both.size[0] > 1.8 * top.size[0]  # a second panel


def _duration_ms(gif) -> int:
    total = 0
    for k in range(gif.n_frames):
        gif.seek(k)
        total += gif.info["duration"]
    return total


def test_eval_metrics_are_scalars_overall_and_per_case():
    rows = [{"world": "columns", "case": 0, "runs": 20, "success_rate": 1.0, "time_mean_s": 1.2, "pmm_bound_s": 0.9},
            {"world": "columns", "case": 1, "runs": 10, "success_rate": 0.4, "time_mean_s": None, "pmm_bound_s": 1.0}]
    m = eval_metrics(rows)
    assert m["eval/success_rate"] == (20 * 1.0 + 10 * 0.4) / 30
    assert m["eval/success_rate/columns_case1"] == 0.4 and "eval/time_mean_s/columns_case1" not in m
    assert m["eval/time_mean_s/columns_case0"] == 1.2 and all(isinstance(v, float) for v in m.values())
    assert torch.tensor(list(m.values())).isfinite().all()
