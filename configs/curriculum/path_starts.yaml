# Start a share of episodes along the guiding path; the share halves each time success from the
# case start reaches success_to_advance over `window` episodes.
name: path_starts
fraction: 0.5
decay: 0.5
min_fraction: 0.05
success_to_advance: 0.7
window: 2000
max_progress: 0.9
# path starts at hover (0), or moving along the path tangent at a speed drawn in [0, speed) m/s
speed: 0.0
# a share of the path starts drawn just before where recent failed episodes ended (0: uniform only), up to
# focus_lead of the path back, from the newest focus_memory failures per case
focus: 0.0
focus_lead: 0.05
focus_memory: 1000
