# The paper's stage reward, sparse worlds (Columns, Office, Racing):
# r = k_p r_p + k_s s(p) + k_wp r_wp + k_obs r_obs + k_w ||w|| + k_pa r_pa
# Ablation (non-perception-aware): reward.terms.perception_aware.weight=0
terms:
  # dmax: progress and s(p) fade as exp(dmax - d) beyond d = dmax m from the guiding path (the
  # third-party reading's s_gd; the paper is silent). dmax: null switches the fading off.
  progress: {weight: 5.0, params: {dmax: 0.5}}
  reached_distance: {weight: 0.01, params: {dmax: 0.5}}
  waypoint: {weight: 5.5}
  obstacle: {weight: -0.5, params: {penalty: 10.0}}
  body_rate: {weight: -0.02}
  perception_aware: {weight: 0.05}
  # Not in the paper: a terminal reward on reaching the goal, so that hovering short of the goal
  # (collecting the positive s(p) and r_pa terms) never pays more than arriving. See docs/rewards.md.
  success: {weight: 30.0}
