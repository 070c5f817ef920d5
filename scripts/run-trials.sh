#!/usr/bin/env bash
# One trial per scenario and planner (3 x 3), one after another, seed N (default 0), into
# OUT/<scenario>_<planner>/, then the table of their summaries. Until the experiment runner
# exists, this is how the README's trial table is made.
#   usage: scripts/run-trials.sh [--seed N] [--out DIR] [--budget S]
set -euo pipefail
cd "$(dirname "$0")/.."
seed=0 out=out/trials budget=120
while [ $# -gt 0 ]; do
  case "$1" in
    --seed) seed=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --budget) budget=$2; shift 2 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "run-trials: unknown option $1" >&2; exit 2 ;;
  esac
done
for scenario in 1 2 3; do
  for planner in nbvsc rvp rvp_vpd; do
    ./build/release/nbvsc trial --scenario "scenarios/scenario$scenario.yaml" --planner "$planner" \
      --seed "$seed" --budget "$budget" --out "$out/scenario${scenario}_$planner"
  done
done
python3 scripts/trial-table.py "$out"/*/summary.json
