#!/usr/bin/env bash
# Dependency rules of the layers: core/ never includes sim/, experiments/ or MuJoCo; public
# headers of core/ include only std, Eigen and the project's own headers. A module's internal
# headers (core/<module>/internal/) may include third-party headers; only that module's .cc files
# and its other internal headers include them, so that nothing else sees those libraries.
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
      --include='*.h' core sim experiments | grep -vE '^core/[^/]+/internal/' || true)
if [ -n "$bad" ]; then
  echo "public headers include third-party libraries (keep them in .cc files):"
  echo "$bad"
  status=1
fi
bad=$(grep -rnE '#include\s*"core/[^/"]+/internal/' core sim experiments tests bench |
      while IFS= read -r hit; do
        file=${hit%%:*}
        module=${hit#*\"core/}
        module=${module%%/*}
        case $file in
          core/$module/internal/* | core/$module/*.cc) ;;
          *) echo "$hit" ;;
        esac
      done)
if [ -n "$bad" ]; then
  echo "internal headers included outside their module's .cc files and internal headers:"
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
