# Safety guard: takes over (until the episode ends) on excessive tilt, low altitude while descending or
# a predicted contact, then brakes and hovers (pafl/guards/recovery.py; docs/transfer.md).
name: recovery
max_tilt_deg: 100.0       # the Columns teacher tilts up to 87 deg in clean flight
min_height: 0.5           # m above the flight volume's floor
horizon_s: 0.3            # s, look-ahead of the low-altitude and contact predictions (clean teacher: >= 0.37 s)
clearance: 0.15           # m, predicted contact distance (= env.clearance)
brake_gain: 8.0           # 1/s, horizontal velocity -> acceleration (saturates above 3.5 m/s: full braking)
height_gains: [6.0, 4.0]  # altitude hold P (1/s^2), D (1/s)
hold_margin: 0.3          # m, hold at least min_height + hold_margin
repel_distance: 0.5       # m, obstacles nearer push the vehicle away
repel_gain: 60.0          # 1/s^2
dodge_horizon_s: 0.5       # s, look-ahead along the velocity for the sideways push
attitude_gain: 10.0       # 1/s, thrust-axis error -> body rate
