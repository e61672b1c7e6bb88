# Drawn forests (world=drawn_forest), PA teacher that perceives and flies straight start-goal lines
# (world.route_around=structure: the guiding path keeps clear of the floor and roof only, so it crosses columns the
# teacher must see and fly round), reading 64 level ranges across its student's 86 deg camera view instead of the
# all-round ring (whose rays, 22.5 deg apart, miss a 0.1 m column 3 m away). Its student may be told the same line
# (student input `route`, configs/recipe/forest/student_route.yaml): what a vehicle told its goal knows. One stage,
# until 3 validations in a row fly >= 85 % on the validation layouts (docs/findings.md).
experiment: drawn_teacher
overrides: [world.route_around=structure, env.observation.azimuths=64, "env.observation.elevations_deg=[0.0]",
            +env.observation.azimuth_span_deg=86]
stages:
  - name: perceive
    stop_when: {success: 0.85, checkpoints: 3}
