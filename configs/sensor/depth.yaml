# Depth camera on every vehicle (pafl.sensors.depth.DepthCamera; docs/sensors.md).
name: depth
backend: auto              # numba on CPU, torch elsewhere; or numba | torch
camera:
  width: 64                # pixels (the autoencoder's input size)
  height: 48
  vfov_deg: 70.0           # vertical FOV, as Flightmare's vision config (fov 70, vertical there too) -> 86.0 deg horizontal
  max_range: 10.0          # m of z-depth; farther or no return reads max_range (Flightmare's depth noise stops at 10 m)
  mount_pos: [0.0, 0.0, 0.0]   # m, camera centre in the body frame (Flightmare's t_BC is [0, 0, 0.3]; pafl's body is a point)
  mount_pitch_deg: 0.0     # optical axis above body x (positive = tilted up)
  noise_k: 0.0             # 1/m, Gaussian std noise_k * z^2 on returns (0: noise-free)
  dropout: 0.0             # probability that a return reads max_range
