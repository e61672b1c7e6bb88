# Drawn Office-like rooms: a row of rooms joined by one doorway per wall, furniture drawn in every room
# (pafl.worlds.families.office_rooms, docs/worlds.md "Drawn worlds"); cases from the first room to the last and
# back, their guiding paths through the doorways. Disjoint seed ranges per split, as drawn_forest.
name: drawn
family:
  name: office_rooms
  length: 14.0             # m along x
  width: 8.0               # m along y
  height: 3.0              # m
  rooms: 3
  door_width: [1.1, 1.6]   # m, per wall
  door_height: 2.1         # m
  furniture: [2, 4]        # pieces per room: desks, cabinets, pillars
  keep_out: 0.8            # m of clearance at starts and goals
splits: {train: [0, 512], val: [100000, 100], test: [200000, 128]}
split: train
max_redraws: 20
path: {}
route_around: all        # all: guiding paths keep clear of every obstacle; structure: of the walls, floor and roof only
                         # (the furniture must be seen to be avoided: pafl.worlds.bank.route_world)
