"""Sensors rendered from a vehicle's pose: the depth camera (registered as ``depth``) and its benchmark, and the
configured sensor built on a world's obstacles (:func:`build_camera`) or attached to an env (:func:`attach_camera`)."""

from __future__ import annotations

from typing import Any

from pafl.registry import SENSORS
from pafl.sensors import bench_depth  # noqa: F401  (registers the "depth" benchmark)
from pafl.sensors.camera import CameraConfig
from pafl.sensors.depth import DepthCamera, add_noise, camera_pose

__all__ = ["CameraConfig", "DepthCamera", "add_noise", "attach_camera", "build_camera", "camera_pose"]


def build_camera(cfg: dict[str, Any], world) -> Any:
    """The configured sensor (``cfg["sensor"]``, a ``SENSORS`` entry) on ``world``'s obstacles."""
    camera = SENSORS.build_section(cfg.get("sensor"), "sensor", geometry=world.geometry)
    if camera is None:
        raise ValueError("the vision pipeline needs a camera: set sensor=depth")
    return camera


def attach_camera(env, cfg: dict[str, Any]) -> Any:
    """Give ``env`` the configured camera unless it has a sensor already; returns the env's sensor."""
    if env.sensor is None:
        env.attach_sensor(build_camera(cfg, env.world))
    return env.sensor
