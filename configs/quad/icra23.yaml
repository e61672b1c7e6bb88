# The paper's real drone: 540 g, about 34 N of thrust (thrust-to-weight about 6.4). Inertia and arm
# are not given in the paper; these are scaled from the planner's model (a pafl choice).
name: icra23
mass: 0.54
arm_length: 0.125
inertia: [0.0007, 0.0007, 0.0012]
thrust_min: 0.0
thrust_max: 8.5           # N per motor, 34 N in all
torque_coeff: 0.05
motor_tau: 0.033
omega_max: [10.0, 10.0, 4.0]    # same yaw-rate choice as planner.yaml
rate_gain: [20.0, 20.0, 10.0]
drag: 0.1
