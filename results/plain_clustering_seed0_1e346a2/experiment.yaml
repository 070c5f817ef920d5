# Seed 0 of the paper's protocol with plain Euclidean clustering (the normal rule off): the
# README's second trial table, beside the paper run's seed-0 trials with the default.
#   nbvsc run experiments/plain_clustering_seed0.yaml -j 2 --out out/plain_clustering_seed0
name: plain_clustering_seed0
description: >-
  The three scenarios and planners, seed 0, 120 s, with completion.clustering.max_normal_angle_rad
  = 0 (clusters link every pair of surface points closer than 1 cm).
scenarios: [../scenarios/scenario1.yaml, ../scenarios/scenario2.yaml, ../scenarios/scenario3.yaml]
planners: [nbvsc, rvp, rvp_vpd]
seeds: [0]
budget_s: 120
overrides: [reconstruction.completion.clustering.max_normal_angle_rad=0]
