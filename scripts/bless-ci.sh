#!/usr/bin/env bash
# Re-blesses the CI regression gate's reference after an intended change of results: runs
# experiments/ci.yaml with the current build and replaces results/ci/ with its output (without
# PLY files and logs) and its report. Commit results/ci/ with the change that moved the results.
#   bash scripts/bless-ci.sh            (JOBS=N for another -j; default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
nbvsc=./build/release/nbvsc
[[ -x "$nbvsc" ]] || { echo "bless-ci: build first ($nbvsc is missing)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$nbvsc" run experiments/ci.yaml -j "${JOBS:-2}" --out "$out/ci"
rm -rf results/ci
cp -r "$out/ci" results/ci
find results/ci \( -name '*.ply' -o -name '*.log' -o -name .lock \) -delete
"$nbvsc" report results/ci
"$nbvsc" report results/ci/ --compare results/ci >/dev/null
echo "results/ci re-blessed from $(git rev-parse --short HEAD)$(git diff --quiet || echo ' (uncommitted changes)')"
