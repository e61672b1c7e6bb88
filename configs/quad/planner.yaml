# The sampling-based planner's drone model (uzh-rpg/sb_min_time_quadrotor_planning drone.yaml),
# the likely simulation model of the paper. shared/reference/drone_models.yaml.
name: planner
mass: 0.85                # kg
arm_length: 0.15          # m, centre to motor
inertia: [0.001, 0.001, 0.0017]   # kg m^2
thrust_min: 0.0           # N per motor
thrust_max: 7.0           # N per motor: 28 N in all, a_max 32.9 m/s^2
torque_coeff: 0.05        # m, rotor drag torque / thrust
motor_tau: 0.033          # s, first-order motor lag (the model gives none; Flightmare's value)
# Body-rate command limits. Roll/pitch: 10 rad/s (the model allows 15; 10 is ample at these
# accelerations and keeps early PPO exploration from tumbling). Yaw: 4 rad/s, a pafl choice: the
# model's 0.3 rad/s would need over 10 s for a half turn, which makes aligning the camera with the
# flight direction (the perception-aware reward) impossible within 1-2 s flights.
omega_max: [10.0, 10.0, 4.0]
rate_gain: [20.0, 20.0, 10.0]   # 1/s, body-rate controller P gains
drag: 0.1                 # N per m/s, linear drag (a pafl choice; the model gives none)
