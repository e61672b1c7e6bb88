# The paper's HITL conditions in simulation: 20 ms of action delay (one control step at 50 Hz) and a
# vehicle 10 % heavier than the model the policy was trained on. The bar of issue 3 is measured here.
action_delay_s: 0.02
obs_delay_s: 0.0
mass_scale: 1.1
thrust_scale: 1.0
state_noise: {pos: 0.0, vel: 0.0, att: 0.0, omega: 0.0}
