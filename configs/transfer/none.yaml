# Sim-to-sim transfer perturbations applied when a policy is flown (pafl-eval): none.
action_delay_s: 0.0
obs_delay_s: 0.0
mass_scale: 1.0
thrust_scale: 1.0
state_noise: {pos: 0.0, vel: 0.0, att: 0.0, omega: 0.0}
