# Topological PRM guiding path (shared/paper/NOTES.md); cached on disk per world, case and these values.
clearance: 0.45           # m, samples and edges keep this from obstacles (>= the 0.15 m contact distance)
samples: 300
neighbours: 14
ellipse_ratio: 1.3
max_ratio: 1.05
alternatives: 6
attempts: 5               # on failure the ellipsoid grows x1.6 and the samples double
minor_margin: 1.0         # m added to the sampling ellipsoid's semi-minor axes
shorten_spacing: 0.2      # m, subdivision before each line-of-sight shortening round
shorten_rounds: 3
seed: 0
via: []                   # [[x, y, z], ...]: points the guide passes, in order, before the first waypoint or the goal
# fields that replace the ones above for one case: {<case index>: {<field>: value}}, e.g. {2: {samples: 1200}}
# (pafl-paths compares settings per case; a state teacher flies only the paths it trained on)
per_case: null
