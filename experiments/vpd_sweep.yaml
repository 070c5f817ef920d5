# A sweep of viewpoint dissimilarity (VpD) for the two planners that use it, with plain RVP as the
# no-VpD reference. VpD of a candidate against a past view is 1 when their directions differ by
# more than theta_thresh_rad or their origins by more than dist_thresh_m, else
# (1 - cos angle) * dist / dist_thresh_m, at most 1 - cos(theta_thresh_rad); its minimum over the
# past views multiplies the candidate's gain, and a candidate below min_vpd is dropped. The axes
# span the paper's values (pi/6, 0.1 m, 0.1) from "VpD never fires" (2 cm: hardly a candidate
# that close to a past view; min 0: no drop) to "VpD drops most candidates" (90 degrees, 2 m,
# min 0.3: a candidate within 2 m and 90 degrees of a past view, as most are, is dropped unless
# it is far from every such view). The report's `vpd_dropped_share` gives the share VpD dropped
# at each setting.
#
# Size: scenario 1 only (its trials are the fastest), 3 x 4 x 3 = 36 grid points x (NBV-SC,
# RVP+VPD) + RVP once, x 5 seeds = 365 trials of the full 120 s budget. With 5 seeds the smallest
# one-sided Mann-Whitney p of a grid point against the paper's setting is 1/252 = 0.004, and its
# Holm adjustment over the 35 other grid points 0.14: the sweep shows where a setting looks
# better, not a significant win; add seeds for that. Measured on the 2-core development machine
# with -j 2: 67 min of wall time (133 trial-minutes; trials 2-47 s, the far corner's end after a
# few views), partly sharing the cores with builds; results/vpd_sweep/performance.md
# (python3 scripts/run-stats.py results/vpd_sweep) has the per-cell figures.
#   nbvsc run experiments/vpd_sweep.yaml -j 2 --out out/vpd_sweep && nbvsc report out/vpd_sweep
name: vpd_sweep
description: >-
  VpD thresholds theta_thresh_rad (3 values) x dist_thresh_m (4) x min_vpd (3), around the
  paper's, for NBV-SC and RVP+VPD, RVP once as the no-VpD reference; scenario 1, seeds 0-4, 120 s.
scenarios: [../scenarios/scenario1.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0, 1, 2, 3, 4]
budget_s: 120
overrides: [write_ply=false]
grid:
  - key: planner.vpd.theta_thresh_rad
    values: ["0.08726646259971647", "0.5235987755982988", "1.5707963267948966"]
  - key: planner.vpd.dist_thresh_m
    values: ["0.02", "0.1", "0.5", "2.0"]
  - key: planner.vpd.min_vpd
    values: ["0", "0.1", "0.3"]
grid_planners: [nbvsc, rvp_vpd]
