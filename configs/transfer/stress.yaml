# Harder than hitl: 20 ms action + 20 ms observation delay (40 ms loop), 10 % heavier, 5 % weaker
# motors, and motion-capture-like state noise (std per quantity, SI units; att in rad).
action_delay_s: 0.02
obs_delay_s: 0.02
mass_scale: 1.1
thrust_scale: 0.95
state_noise: {pos: 0.02, vel: 0.1, att: 0.02, omega: 0.1}
