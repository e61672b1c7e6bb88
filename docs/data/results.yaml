# The prose of docs/results.md, section by section; the tables come from the JSON each names. make results renders it.
intro: >-
  Every table here is rendered by `make results` (`python -m pafl.cli.results`) from the JSON named beside it; do
  not edit this page, edit `docs/data/results.yaml` or refresh the JSON. Each figure was printed by the command
  beside it on this project's 2-core CPU machine (torch 2.13.0 CPU, no GPU), shared and noisy. What was learnt from
  them is in [findings.md](findings.md); the policies are in [assets.md](assets.md). The lab notebook this page
  replaced, with every section other docs and comments cite by name ("Moving path starts", ...), is
  `git show 41dcc0e:docs/results.md`.
table1:
  title: Table I, every world and case
  command: "`make table1` (`pafl-table1 --out runs/table1`): 20 runs per case from uniform starts, 5 min 40 s wall alone at fa47c19"
  notes:
    - >-
      Every state policy flies every case it was trained for, one policy per world, at 100 %; 20 runs give a 95 %
      Wilson interval of 84-100 % for 20/20, so "at least 95 %" is what the sample can claim, not more.
    - >-
      The time bar (at most 1.25 x the point-mass bound) is met on every Columns, Racing and Racing MW case and on
      Office case 2; not on Office cases 0, 1, 3. Office's bound is the one through its doorways (a certified lower
      bound that sees the walls, docs/worlds.md "Rooms and doorways"; `pafl-paths world=office --doorways`), 1.15 /
      1.13 / 1.05 / 1.05 s beside the straight line's 1.13 / 1.12 / 1.04 / 0.99 s. It ignores the speed a turn
      costs, so it sits well under what Office's turning routes allow: against the PMM plan (a feasible
      collision-free point-mass time) the state policies fly at 0.83-1.06 x.
    - >-
      Columns case 0 is the only case whose layout the paper published; the other Columns and Racing cases are
      pafl's own, and Office is a stand-in map (docs/worlds.md).
generalise:
  title: Policies on layouts they have never seen (drawn worlds)
  command: "`make generalise` (`pafl-generalise --classical-layouts 8 --out runs/generalise`): every test case flown once from a start drawn around it, 12 min 15 s wall here beside one training (test paths cached; 21 min beside two distillations)"
  notes:
    - >-
      The test layouts (seeds 200000-200127 of each family) are never trained on; the teachers trained on seeds
      0-511 and were validated on 100000-100099 (docs/worlds.md, "Drawn worlds"). The drawn-world teachers observe
      no world position (env.observation=perceive); the `_fixed_map` rows are Table I's Columns (forest) and Office
      (rooms) rows, trained on one map of the same kind.
    - >-
      The forest teachers are short of the issue's bar (95 % at <= 1.3 x the point-mass bound): 88.3 % (PA, after a
      polish stage: 93 % on validation) and 86.3 % (k_pa = 0) at 1.54 and 1.48 x (configs/recipe/forest/). The rooms
      teachers pass the second family's bar (90 %): 95.7 % (PA), 94.9 % (k_pa = 0), and the hard-wired yaw teacher
      (env.action=yaw_to_velocity, recipe rooms/teacher_yaw) 91.4 %. Rooms' time / PMM is against the straight-line
      bound, which passes through the walls. The rooms vision students (recipes rooms/student_pa, rooms/student_nonpa: DAgger over the 512 training
      layouts, 256 vehicles a round, the best of 10 rounds on the validation layouts kept) fly 66.8 % (PA) and
      68.4 % (k_pa = 0) of the unseen rooms. Told the floor plan's route (rooms/student_route, from teacher_route,
      whose guiding paths keep clear of the walls only, world.route_around=structure) the PA student flies 89.8 %,
      past the issue's 85 %. On the same walls-only paths the k_pa = 0 and hard-wired yaw teachers (recipes
      rooms/state_nonpa_route, rooms/teacher_yaw_route; neither met its rule of 3 validations >= 88 %, both ended at
      1000 iterations) fly 84.4 % [79.4-88.3] and 80.1 % [74.8-84.5] of 256 flights, their students told the route
      86.7 % [82.0-90.3] and 77.7 % [72.2-82.4]. In the forest, told the straight start-goal line (forest/student_route,
      from forest/teacher_route: a teacher on straight lines reading 64 level ranges across the camera's 86 deg),
      the PA student flies 83.6 % [78.6-87.6] and its teacher 88.3 % [83.8-91.7], the student 0.9 % slower; short of
      the forest student bar (90 %). No forest student with today's inputs ships (findings.md). Table III is the next
      sections.
    - >-
      The classical row flies only the first 8 layouts (one trajectory optimisation per case, 10-26 s each here with
      one training beside it, 28-55 s beside two distillations),
      at its minimum-time plan (time scale 1, no per-layout search); on rooms it found no plan for 5 of the 16
      cases (IPOPT's iteration limit, or no collision-free trajectory after 30 rounds of via balls).
table3:
  title: Table III with statistics, every world
  command: "`make ablation SEEDS=3 WORLDS=<world> RUNS=50` (`pafl-ablation --seeds 3 --worlds <world> --runs 50`): 3 distillation seeds per teacher row, each student and its teacher flown 50 times per case on the same starts"
  summary_title: Every case pooled, per world
  notes:
    - >-
      The paper's claim (PA student 100 %, non-PA 70 %) is not reproduced on any world: pafl's k_pa = 0 students fly
      93-100 % everywhere; the one world with a difference in the paper's direction is Columns (from its case 0).
    - >-
      The PA reward does what it says: PA teachers and students keep the camera nearer the path direction (yaw error
      column), but with pafl's camera (86 degrees wide, tilted up 45 degrees) a student that looks 60 degrees off
      the path still sees enough.
    - >-
      These students were distilled from the Table I teachers of their day (the study folders' config, in git
      history: docs/assets.md); a rerun distils from today's rows and is a study of them.
table3_unseen:
  title: Table III on unseen layouts
  command: "`make ablation SEEDS=3 WORLDS=rooms ROWS=\"state_nonpa teacher_pa teacher_yaw\" HFOV=\"60 90\" HFOV_ROWS=\"state_nonpa teacher_pa\"` (`pafl-ablation --seeds 3 --worlds rooms --rows state_nonpa teacher_pa teacher_yaw --hfov 60 90 --hfov-rows state_nonpa teacher_pa --ship assets/table3_unseen`): 3 distillation seeds per teacher row and camera, each student (its recipe, configs/recipe/rooms/student_*.yaml) and its teacher flown once on every case of the 128 test layouts"
  summary_title: Every case pooled
  notes:
    - >-
      The test layouts are seeds 200000-200127 of drawn rooms (never trained on: the students distilled on seeds
      0-511 and were validated on 100000-100099). Three cameras, each tilted up 15 degrees: the recipes' (86 degrees
      wide, the rows without a FOV), 60 and 90 degrees wide (the vertical FOV follows from the 64 x 48 image), for
      PA and k_pa = 0; the hard-wired yaw row at the recipes' camera only. The students distilled with 128 vehicles
      per DAgger round and 30 passes, the recipes of the study's commit; the recipes now use 256 and 15, which lift
      a student by 7-9 points at one seed (findings.md).
    - >-
      The hard-wired yaw row (env.action=yaw_to_velocity, its teacher trained by recipe rooms/teacher_yaw) sets
      the yaw rate to turn the camera towards the direction of flight, as DiffPhysDrone and DiffAero do, instead
      of learning it from r_pa.
table3_route:
  title: Table III among students told the route
  folder: table3_route
  command: "`make ablation SEEDS=3 WORLDS=rooms ROWS=\"state_nonpa_route teacher_route teacher_yaw_route\" OUT=runs/ablation/route` (`pafl-ablation --seeds 3 --worlds rooms --rows state_nonpa_route teacher_route teacher_yaw_route --out runs/ablation/route --ship assets/table3_route`): 3 distillation seeds per teacher row, each student (its recipe, configs/recipe/rooms/student_*_route.yaml) and its teacher flown once on every case of the 128 test layouts"
  summary_title: Every case pooled
  notes:
    - >-
      The teachers fly guiding paths planned around the walls only (world.route_around=structure), so they must see
      the furniture the paths cross, and their students are told that route (student input `route`) beside today's
      inputs; the recipes' camera only (86 degrees wide, tilted up 15 degrees). Each seed-0 student is its recipe's
      shipped run; seeds 1 and 2 distilled in the study.
    - >-
      The PA student's lead is its teacher's: the k_pa = 0 and hard-wired yaw teachers on these paths met no rule
      of 3 validations >= 88 % in their 1000 iterations, and each student flies within 3 points of its teacher
      (findings.md).
camera:
  title: The camera study, Racing MW
  command: "`make camera-study` (`pafl-camera-study --world racing_mw --hfov 60 90 120 --pitch 0 45 --seeds 1 --runs 50`): one student per camera and teacher row, seed 0, 50 flights each"
  notes:
    - >-
      The PA student is never worse and better in 4 of 6 cameras, most with a level camera; but each cell is one
      distillation seed, and a sign test over the 6 settings (4 better, 2 ties) gives p = 0.125: not
      distinguishable at this sample size, except perhaps 90 degrees / 0 degrees.
    - The paper's 100 % vs 70 % is reached by no cell.
throughput:
  title: Throughput
  notes:
    - Numba kernels run on torch's intra-op thread count, 2 here (`OMP_NUM_THREADS`; `PAFL_NUMBA_THREADS` fixes it, docs/architecture.md).
    - The figure at 41dcc0e (a simpler env, before the guiding path's per-step queries) was 530 719 env steps/s; the breakdown of today's step is in docs/speed.md.
latency:
  title: Latency (Table II shape)
  notes:
    - "The bar: at most 0.3 ms total median."
