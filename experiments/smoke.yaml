# A quick look, and the runner's tests: every scenario and planner once, 20 s of plan length.
#   nbvsc run experiments/smoke.yaml -j 2 --out out/smoke
name: smoke
description: >-
  The paper's three scenarios and three planners, seed 0, 20 s plan length each.
scenarios: [../scenarios/scenario1.yaml, ../scenarios/scenario2.yaml, ../scenarios/scenario3.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0]
budget_s: 20
