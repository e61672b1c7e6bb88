# Drawn Columns-like forests: a layout per env, re-drawn at every reset (pafl.worlds.bank, docs/worlds.md
# "Drawn worlds"). Train, validation and test layouts come from disjoint seed ranges; the test range is never
# trained on (pafl-generalise flies it and prints it with every table).
name: drawn
family:
  name: columns_forest
  half_size: 10.0          # m: x, y in [-10, 10], as the Columns map
  height: 2.8              # m, floor to roof, as the Columns map
  density: [0.2, 0.3]      # columns per m², per layout (Columns: 0.25)
  radius: [0.08, 0.14]     # m, per column (Columns: 0.10)
  cases: 2                 # start/goal pairs per layout
  case_length: [12.0, 18.0]  # m, straight-line start-goal distance (Columns' cases: 13.5 and 20)
  case_z: [1.1, 1.5]       # m (Columns: 1.3)
  keep_out: 0.8            # m of clearance at starts and goals
splits: {train: [0, 512], val: [100000, 100], test: [200000, 128]}   # [first seed, count] per split
split: train
max_redraws: 20            # draws of one seed (no room for a case, or no path) before an error
path: {}                   # guiding-path planner settings for every layout (configs/path/prm.yaml's fields)
route_around: all        # all: guiding paths keep clear of every obstacle; structure: of the floor and roof only
                         # (straight start-goal lines; pafl.worlds.bank.route_world)
