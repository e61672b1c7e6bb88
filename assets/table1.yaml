# The shipped policies of Table I (pafl-table1, make table1): world -> paper policy -> run dir (relative to the
# repository root). Each run dir holds config.yaml and its checkpoint (the one selection.json names, else the
# newest model_<it>.pt). Policy names are the paper's: state_nonpa (k_pa = 0), teacher_pa, student_pa.
columns:
  # Since 2026-12-18 (later): both rows in one stage each on guiding paths chosen per case by their collision-free
  # plan time (experiment=columns_teacher_paths / columns_nopa_paths, seed 1: path.per_case gives cases 2 and 3
  # 1200 PRM samples; moving path starts; the stopping rule reads both bars), the PA row to both bars in 7 min 42 s
  # alone (docs/results.md, "Guiding paths chosen by their plan time"). The rows before: PA
  # assets/seeds/columns_teacher_speed_s1 (two stages, experiment=columns_teacher_speed then _fast, 10 min 38 s alone),
  # k_pa = 0 assets/columns_nopa_timecost (from scratch for minimum time, then on twice, 44 min); their students
  # assets/columns_student_speed_s1, assets/columns_student_nopa_timecost. Each student is distilled from the
  # teacher in its row
  state_nonpa: assets/seeds/columns_nopa_paths_s1
  teacher_pa: assets/seeds/columns_teacher_paths_s1  # one policy for all four cases (assets/columns_teacher: case 0 only)
  student_pa: assets/columns_student_paths_s1  # depth + v, R, omega, last action, next waypoint; from the row above
  student_nonpa: assets/columns_student_nopa_paths_s1  # the same student from columns_nopa_paths_s1
office:
  # PA: trained from scratch in one command with path starts already flying (experiment=office_teacher seed=2,
  # curriculum.speed 12: assets/office_teacher_speed), then a last stage for minimum time (experiment=office_teacher_fast:
  # s(p) off, a cost per second of flight, r_pa as a penalty, the annealing restarted; its checkpoint 600, chosen by the
  # 100-run evaluations of the run's last four). k_pa = 0: the hover-start teacher assets/office_nopa (825) trained on
  # with 100 validation flights per case (assets/office_nopa_stable), then the same last stage with moving starts
  # (experiment=office_nopa_fast). docs/results.md, "Moving path starts" and "A minimum-time last stage on the
  # moving-start teachers". Since 2026-12-18 each row is that last stage trained on three times more
  # (experiment=office_teacher_again / office_nopa_again, then twice more from the run dir; docs/results.md, "Office: the
  # minimum-time stage trained on again"); the rows before are assets/office_teacher_fast, assets/office_nopa_fast.
  # Since 2026-12-18 (afternoon) both rows are that chain from scratch with cases 0 and 3 on door routes named by
  # path.per_case.<c>.via (experiment=office_teacher_doors seed=2 / office_nopa_doors, then _fast, then _again twice;
  # docs/results.md, "Office along chosen doors"); the rows before: assets/office_teacher_again, assets/office_nopa_again.
  # Since 2026-12-18 (evening) the k_pa = 0 row is that chain with case 1 on a door route too (D2, D3, D5:
  # experiment=office_nopa_routes, then _fast, then _again twice; docs/results.md, "Office case 1 through three
  # doors"); the row before: assets/office_nopa_doors. The PA row likewise (experiment=office_teacher_routes, seed 0,
  # then its _fast and _again twice); the row before: assets/office_teacher_doors (seed 2 on the new routes:
  # assets/attempts/office_teacher_routes_s2).
  # Each student is distilled from the teacher in its row
  state_nonpa: assets/office_nopa_routes
  teacher_pa: assets/office_teacher_routes
  student_pa: assets/office_student_routes  # from office_teacher_routes (the row above); assets/office_student_doors from
                                            # office_teacher_doors, assets/office_student_again from office_teacher_again,
                                            # assets/office_student_fast from office_teacher_fast
  student_nonpa: assets/office_student_nopa_routes  # from office_nopa_routes (the row above; assets/office_student_nopa_doors:
                                                   # from office_nopa_doors, assets/office_student_nopa_again: from office_nopa_again)
racing:
  # k_pa = 0: trained on for minimum time (experiment=racing_nopa_fast: s(p) off, a cost per second of flight, the
  # annealing restarted; assets/racing_nopa_fast, without the last two: case 0 at 1.251 x); PA: trained from scratch with r_pa
  # in its penalty form (experiment=racing_teacher; the paper-form teacher trained on for minimum time,
  # assets/racing_teacher_fast, flies case 0 at 1.43 x its PMM bound)
  state_nonpa: assets/racing_nopa_restart
  teacher_pa: assets/racing_teacher_pa_penalty
  student_pa: assets/racing_student_pa_penalty  # as the Columns student, from racing_teacher_pa_penalty (the row above;
                                                # assets/racing_student_all: from racing_teacher)
  student_nonpa: assets/racing_student_nopa_restart  # from racing_nopa_restart (assets/racing_student_nopa_all: from racing_nopa)
racing_mw:
  # PA: trained from scratch in two stages with focused path starts (experiment=racing_mw_teacher_focus, then
  # racing_mw_teacher_focus_fast; docs/results.md, "Focused path starts"); before it assets/racing_mw_teacher_stable
  # (6.92 s, 1.17 x: the earlier session's 2650-iteration teacher fine-tuned with the stabilised settings).
  # k_pa = 0: trained from scratch in three stages with a missed gate priced as a crash (experiment=racing_mw_nopa_miss,
  # then racing_mw_nopa_miss_fast, then racing_mw_nopa_miss_again), both bars in 29 min 17 s alone on one thread, one
  # seed of three (docs/results.md, "Racing MW k_pa = 0 from scratch"); before it assets/racing_mw_nopa_stable (6.91 s,
  # the earlier session's teacher fine-tuned with the stabilised PPO settings, hours of training in all)
  state_nonpa: assets/seeds/racing_mw_nopa_miss_s1/short
  teacher_pa: assets/racing_mw_teacher_focus/fast
  student_pa: assets/racing_mw_student_focus  # from the row above (assets/racing_mw_student: seed 2 of the Table III
                                              # study from assets/racing_mw_teacher, its smallest DAgger last-3 spread)
  student_nonpa: assets/racing_mw_student_nopa_miss  # from the row above (assets/table3/racing_mw/state_nonpa_s1: seed 1
                                                  # of the Table III study, from assets/racing_mw_nopa)
