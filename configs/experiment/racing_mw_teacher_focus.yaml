# @package _global_
# The Racing MW PA teacher from scratch with focused path starts: racing_mw_teacher_speed (moving starts at 0-15
# m/s, _stable_updates, the success rule) with half of the path starts drawn just before where recent failed
# episodes ended (curriculum.focus, docs/rewards.md). Why: without it the run sat at about 25 % training success
# for 500 iterations at the split-S (the gate at 3.9 m and the one straight below it at 1.0 m) and first flew the
# track at iteration 750 (rule at 850, 31.4 min); with it (seed 0), 100 % validation from 375 and the rule at 475.
# Not shown to be the cause: seed 1 met the rule at 450 with focus and at 425 without, seed 2 with focus had not
# flown the track by 550 (docs/results.md, "Focused path starts"). racing_mw_teacher_focus_fast.yaml is the
# minimum-time second stage.
defaults:
  - racing_mw_teacher_speed
  - _self_
run_name: racing_mw_teacher_focus
curriculum: {focus: 0.5}
