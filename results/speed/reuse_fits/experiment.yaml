# The paper's protocol with one speed switch on: a due shape whose cluster is point for point the
# one of its last, converged fit keeps that fit instead of being fitted again (docs/defaults.md,
# "Other switches"). Read beside experiments/paper.yaml: only this key differs.
# What it buys and costs: docs/performance.md, "Speed switches on the paper protocol".
#   nbvsc run experiments/speed_reuse_fits.yaml -j 2 --out out/speed_reuse_fits
name: speed_reuse_fits
description: >-
  The paper's protocol (3 scenarios x 3 planners x seeds 0-9 x 120 s) with converged fits of
  unchanged clusters kept (reuse_unchanged_fits=true).
scenarios: [../scenarios/scenario1.yaml, ../scenarios/scenario2.yaml, ../scenarios/scenario3.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
budget_s: 120
overrides:
  - reconstruction.completion.reuse_unchanged_fits=true
