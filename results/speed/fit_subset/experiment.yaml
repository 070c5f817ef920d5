# The paper's protocol with one speed switch on: each superellipsoid fit uses an evenly strided
# subset of at most 500 of its cluster's points (docs/defaults.md, "Other switches"); normals,
# centre estimates and missing surfaces still use every point. 500 is about 40 points per fitted
# parameter, a third to a sixth of a typical scenario-3 cluster; it was chosen before this run
# and not tuned. Read beside experiments/paper.yaml: only this key differs.
# What it buys and costs: docs/performance.md, "Speed switches on the paper protocol".
#   nbvsc run experiments/speed_fit_subset.yaml -j 2 --out out/speed_fit_subset
name: speed_fit_subset
description: >-
  The paper's protocol (3 scenarios x 3 planners x seeds 0-9 x 120 s) with every fit on at most
  500 of its cluster's points (max_fit_points=500).
scenarios: [../scenarios/scenario1.yaml, ../scenarios/scenario2.yaml, ../scenarios/scenario3.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
budget_s: 120
overrides:
  - reconstruction.completion.max_fit_points=500
