# A sweep of viewpoint dissimilarity (VpD) for the two planners that use it, with plain RVP as the
# no-VpD reference. VpD of a candidate against a past view is 1 when their directions differ by
# more than theta_thresh_rad or their origins by more than dist_thresh_m, else
# (1 - cos angle) * dist / dist_thresh_m, at most 1 - cos(theta_thresh_rad); its minimum over the
# past views multiplies the candidate's gain, and a candidate below min_vpd is dropped. Each axis
# spans the paper's value (pi/6, 0.1 m, 0.1) from "VpD never fires" (5 degrees, 2 cm, min 0: no
# drop, and hardly a candidate that close to a past view) to "VpD drops most candidates" (90
# degrees, 0.5 m, min 0.3: every candidate within 0.5 m and 90 degrees of a past view).
#
# Size: scenario 1 only (its trials are the fastest), 3 x 3 x 3 = 27 grid points x (NBV-SC,
# RVP+VPD) + RVP once, x 6 seeds = 330 trials of the full 120 s budget. Six seeds, so that the
# smallest one-sided Mann-Whitney p of a grid point against the paper's setting (1/924) survives a
# Holm adjustment over the 26 other grid points. Measured: see results/vpd_sweep/README.md.
#   nbvsc run experiments/vpd_sweep.yaml -j 2 --out out/vpd_sweep && nbvsc report out/vpd_sweep
name: vpd_sweep
description: >-
  VpD thresholds theta_thresh_rad x dist_thresh_m x min_vpd (3 values each, the paper's in the
  middle) for NBV-SC and RVP+VPD, RVP once as the no-VpD reference; scenario 1, seeds 0-5, 120 s.
scenarios: [../scenarios/scenario1.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0, 1, 2, 3, 4, 5]
budget_s: 120
overrides: [write_ply=false]
grid:
  - key: planner.vpd.theta_thresh_rad
    values: ["0.08726646259971647", "0.5235987755982988", "1.5707963267948966"]
  - key: planner.vpd.dist_thresh_m
    values: ["0.02", "0.1", "0.5"]
  - key: planner.vpd.min_vpd
    values: ["0", "0.1", "0.3"]
grid_planners: [nbvsc, rvp_vpd]
