# The regression gate of CI (.ci/run): every scenario and planner, 3 seeds, 60 s of plan length,
# 27 trials; 2.5 min with -j 2 on the 2-core development machine. The reference is
# results/ci/ (bash scripts/bless-ci.sh writes it); `nbvsc report out/ci --compare results/ci`
# fails when a cell's mean leaves its band:
#   |new - reference| <= max(abs, rel * |reference|)
# Results are a function of build, config and seed, so on an unchanged build every metric but
# the planning time (wall time) repeats exactly; the bands say how far an intended change may
# move a cell of 3 seeds before it counts as a regression and needs a new reference.
name: ci
description: >-
  Reduced protocol for the CI regression gate: scenarios 1-3 x NBV-SC, RVP, RVP+VPD x seeds 0-2,
  60 s of plan length each.
scenarios: [../scenarios/scenario1.yaml, ../scenarios/scenario2.yaml, ../scenarios/scenario3.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0, 1, 2]
budget_s: 60
overrides: [write_ply=false]
gate:
  - {metric: volume_accuracy_fitted, abs: 5.0}  # percentage points
  - {metric: chamfer_r2t, abs: 1.0}             # mm
  - {metric: f_score_5mm, abs: 5.0}             # percentage points
  - {metric: detected, abs: 1.5}                # fruits
  - {metric: views, rel: 0.2}
  - {metric: planning_time, rel: 1.5}           # wall time: only a 2.5-fold slowdown fails
