# @package _global_
# A vision student on drawn worlds (issue "Perceive, don't memorise (2 of 2)"): distilled by DAgger from a teacher
# that perceives (configs/recipe/<family>/teacher_pa.yaml) over the training layouts of world.splits (a new layout
# at every reset), validated after every round and evaluated on the validation layouts; pafl-generalise flies it on
# the test layouts. It sees what the Table I students see (depth, v, R(q), body rates, last action and the next
# target relative to the vehicle), never the obstacles, the path or its world position; rooms/student_route adds the
# route of a floor plan's path (input `route`, world.route_around=structure only). Its recipes:
# configs/recipe/<family>/student_*.yaml (`pafl-vision recipe=rooms/student_pa`).
defaults:
  - override /world: drawn_rooms
  - override /quad: planner
  - override /sensor: depth
  - override /encoder: paper_ae
  - override /distill: dagger
  - override /student: mlp
  - override /logger: none
  - _self_
run_name: drawn_student
# the teacher's env (its observation is copied from its run, pafl.vision.pipeline.teacher_config)
env: {cases: all, obs_frame: case, case_sampler: {name: uniform}}
sensor:
  camera: {mount_pitch_deg: 45.0}  # tilted up, as the Table I students (the teacher flies pitched nose-down)
student:
  teacher: assets/generalise/rooms/teacher_pa/model_250.pt
  inputs: [velocity, rotation, body_rates, last_action, next_target]
  collect: {num_envs: 256}        # vehicles per DAgger round (x 200 steps); 128 gave students 7-9 points less
distill: {rounds: 9, validate_runs: 200,  # every case of the 100 validation layouts once, after every round
          epochs: 15}             # half the default passes over twice the records: about the same fitting time
eval: {runs_per_case: 1, cases: all}      # the final check: every case of the validation layouts once
