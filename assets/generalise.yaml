# What pafl-generalise (make generalise) flies: per family, its drawn world (configs/world/<world>.yaml, whose
# test split is flown and never trained on), the Table I world whose shipped rows (assets/table1.yaml) fly the same
# test layouts as the memorisation baseline (<policy>_fixed_map), and the family's own policies (shipped dirs).
forest:
  world: drawn_forest
  fixed_map: columns
  policies: {}
rooms:
  world: drawn_rooms
  fixed_map: office
  policies: {}
