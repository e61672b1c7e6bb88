# Topological PRM guiding path (shared/paper/NOTES.md); cached on disk per world, case and these values.
clearance: 0.45           # m, samples and edges keep this from obstacles (>= the 0.15 m contact distance)
samples: 300
neighbours: 14
ellipse_ratio: 1.3
max_ratio: 1.05
alternatives: 6
attempts: 5
seed: 0
