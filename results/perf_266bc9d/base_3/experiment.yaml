# The paper's protocol: 3 scenarios x 3 planners x 10 trials x 120 s of plan length, the
# defaults of every component (docs/runner.md).
#   nbvsc run experiments/paper.yaml -j 2 --out out/paper
name: paper
description: >-
  NBV-SC against RVP and RVP+VPD in the three scenarios, seeds 0-9, 120 s plan length each.
scenarios: [../scenarios/scenario1.yaml, ../scenarios/scenario2.yaml, ../scenarios/scenario3.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
budget_s: 120
