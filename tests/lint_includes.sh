#!/usr/bin/env bash
# Dependency rules (DESIGN.md section 2): core/ never includes sim/, experiments/ or MuJoCo; public
# headers of core/ include only std, Eigen and the project's own headers.
set -u
cd "$(dirname "$0")/.." || exit 2
status=0
bad=$(grep -rnE '#include\s*[<"](mujoco/|sim/|experiments/|GL/)' core || true)
if [ -n "$bad" ]; then
  echo "core/ includes sim, experiments, MuJoCo or GL (dependencies run one way):"
  echo "$bad"
  status=1
fi
bad=$(grep -rnE '#include\s*<(yaml-cpp|pcl|octomap|ceres|ompl|urdf|mujoco|png|GL|nanoflann|nlohmann)' \
      --include='*.h' core sim experiments || true)
if [ -n "$bad" ]; then
  echo "public headers include third-party libraries (keep them in .cc files):"
  echo "$bad"
  status=1
fi
bad=$(grep -rnE 'std::random_device|[^a-zA-Z_]s?rand\(|Random\(\)|hardware_concurrency' \
      --include='*.h' --include='*.cc' core sim experiments || true)
if [ -n "$bad" ]; then
  echo "nondeterminism (seed explicitly through nbv::Rng):"
  echo "$bad"
  status=1
fi
[ $status -eq 0 ] && echo "include rules hold"
exit $status
