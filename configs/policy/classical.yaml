# The classical row of Table I (docs/classical.md): a minimum-time point-mass trajectory planned with the
# full map through the case's targets, tracked at 50 Hz with collective thrust + body rates.
name: classical
time_scale: 1.0            # >= 1: fly the plan this many times slower (p(t / λ)); 1 is the minimum-time plan
lookahead_s: 0.04          # s, the reference acceleration is read this far ahead (rate loop and motor lag)
planner:                   # pafl.classical.planner.PlannerConfig
  segments: 8              # constant-thrust intervals per leg of the PMM programme
  margin: 0.1              # m beyond env.clearance that the planned trajectory keeps from obstacles and bounds
  gate_speed: 1.0          # m/s, least forward speed through a gate
  max_rounds: 30           # rounds of adding via balls where the trajectory collides
  samples_per_segment: 8   # collision-check samples per interval
  max_iter: 3000           # IPOPT iterations per solve
  modes: [push, path]      # via balls pushed sideways out of obstacles, or on the guiding path: both tried, faster kept
controller:                # a registered tracking controller and its gains
  name: geometric
  kp: 16.0                 # 1/s^2, position error -> acceleration
  kv: 8.0                  # 1/s, velocity error -> acceleration
  k_tilt: 12.0             # 1/s, tilt error -> roll/pitch rate
  k_yaw: 3.0               # 1/s, yaw error -> yaw rate (yaw is held at the start's)
  thrust_fraction: 0.9     # share of the full thrust the controller may ask (the rest steers)
  min_up_g: 0.5            # least vertical thrust acceleration, in g
