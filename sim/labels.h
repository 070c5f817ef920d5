#pragma once

#include <cstdint>

namespace nbv::sim {

// Ground-truth segmentation labels (MuJoCo segment rendering). Used by the evaluator and tests,
// never by a planner or the mapping pipeline.
namespace labels {
constexpr std::int32_t kBackground = 0;
constexpr std::int32_t kRoom = 1;   // floor, walls
constexpr std::int32_t kRobot = 2;  // arm, camera
constexpr std::int32_t kMount = 3;  // pole or gantry
constexpr std::int32_t kStem = 4;   // stems, branches, petioles, peduncles
constexpr std::int32_t kLeaf = 5;
constexpr std::int32_t kFruitBase = 1000;  // fruit with id k has label kFruitBase + k

constexpr bool IsFruit(std::int32_t label) { return label >= kFruitBase; }
constexpr int FruitId(std::int32_t label) { return label - kFruitBase; }
}  // namespace labels

}  // namespace nbv::sim
