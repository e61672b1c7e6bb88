# reward=altitude_hold: the paper's stage reward (pafl's reward/pa) plus an altitude hold and a tilt penalty.
defaults:
  - pa                   # reward/pa.yaml of pafl, in this group; the terms below are added to its terms
  - _self_

terms:
  altitude: {weight: -0.1, func: altitude_error, params: {z_ref: 1.3}}   # -0.1 per m off 1.3 m, per step
  tilt: {weight: -0.05}                                                    # -0.05 (1 - cos tilt), per step
