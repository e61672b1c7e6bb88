# @package _global_
# The recurrent vision student on Racing MW (issue 9: MLP vs recurrent): the same teacher, camera, inputs,
# frames budget and DAgger rounds as `racing_mw_student`, with `student: gru` (a 64-unit GRU before a [128] head,
# its hidden state carried between control steps). `pafl-vision experiment=racing_mw_student_gru`.
defaults:
  - racing_mw_student
  - override /student: gru
  - _self_
run_name: racing_mw_student_gru
