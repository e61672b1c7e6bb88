# Safety guard: takes over (until the episode ends) on excessive tilt, low altitude while descending, a
# predicted contact or a predicted exit from the flight volume, then brakes and hovers
# (pafl/guards/recovery.py; docs/transfer.md).
name: recovery
max_tilt_deg: 100.0       # the Columns teacher tilts up to 87 deg in clean flight
min_height: 0.5           # m above the flight volume's floor
horizon_s: 0.3            # s, look-ahead of the low-altitude and contact predictions (clean teacher: >= 0.37 s),
                          # and the reaction time added to the stopping distance of the bounds prediction
clearance: 0.15           # m, predicted contact distance (= env.clearance)
brake_gain: 8.0           # 1/s, horizontal velocity -> acceleration (saturates above 3.5 m/s: full braking)
brake_speed: 1.0          # m/s, below this horizontal speed braking is over and the altitude is held
height_gains: [6.0, 4.0]  # altitude hold P (1/s^2), D (1/s)
hold_margin: 0.3          # m, hold at least min_height + hold_margin from floor and ceiling
repel_distance: 0.5       # m, obstacles nearer push the vehicle away
repel_gain: 60.0          # 1/s^2
dodge_horizon_s: 0.5      # s, look-ahead along the velocity for the sideways push
attitude_gain: 10.0       # 1/s, thrust-axis error -> body rate
line_gains: [30.0, 10.0]  # P (1/s^2), D (1/s) on the offset across the take-over line while braking along it
