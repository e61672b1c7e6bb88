"""Sensors rendered from a vehicle's pose: the depth camera (registered as ``depth``) and its benchmark."""

from pafl.sensors import bench_depth  # noqa: F401  (registers the "depth" benchmark)
from pafl.sensors.depth import CameraConfig, DepthCamera, add_noise, camera_pose

__all__ = ["CameraConfig", "DepthCamera", "add_noise", "camera_pose"]
