# PyBullet rigid body (DIRECT mode) behind the same action path as analytic: rate controller ->
# allocation -> first-order motors (shared code), the wrench applied as external force and torque.
# The world's obstacles are built as PyBullet collision shapes; engine contact also ends an episode.
name: pybullet
dt: 0.02                  # s, control period (50 Hz), as analytic
substeps: 4               # physics steps per control step (5 ms each), as analytic
bodies_per_client: 0      # vehicles per DIRECT client; 0: all in one client (fastest, docs/transfer.md)
collision_radius: 0.15    # m, vehicle collision sphere for engine contact (= env.clearance)
