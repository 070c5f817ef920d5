#include "core/mapping/tsdf_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>

#include "core/common/check.h"
#include "core/config/config_check.h"

namespace nbv::mapping {
namespace {

// Coordinates beyond this are treated as garbage: it keeps every voxel index far inside int64
// for any positive voxel size the config allows in practice.
constexpr double kMaxAbsCoordinateM = 1e5;

// Neighbouring distances that differ by more than this many voxels are not a surface. Projective
// distances change by voxel / cos(angle between ray and surface normal) per voxel, so 3 keeps
// crossings seen at up to ~70 degrees from a single view.
constexpr double kMaxSurfaceJumpVoxels = 3.0;

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

bool IsSane(const Eigen::Vector3d& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxAbsCoordinateM;
}

std::int64_t FloorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

bool LexLess(const Eigen::Matrix<std::int64_t, 3, 1>& a,
             const Eigen::Matrix<std::int64_t, 3, 1>& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

}  // namespace

size_t TsdfMap::Index3Hash::operator()(const Index3& index) const {
  std::uint64_t h = SplitMix64(static_cast<std::uint64_t>(index.x()));
  h = SplitMix64(h ^ static_cast<std::uint64_t>(index.y()));
  h = SplitMix64(h ^ static_cast<std::uint64_t>(index.z()));
  return static_cast<size_t>(h);
}

// n^3 voxels, x fastest, then y, then z, stored by rows of n voxels along x: a row gets memory
// when it is first written (zeroed: unobserved), in chunks of kRowsPerChunk rows, and a row never
// written has none and reads as absent. A fruit's band touches a few rows of each block it
// crosses; a block whose whole n^3 voxels were reserved (calloc, 2 MiB) had most of its pages
// committed anyway, since a 4 KiB page holds 8 rows and the band's rows are spread over them:
// 129 blocks held ~270 MB in an S2 trial.
class TsdfMap::Block {
 public:
  explicit Block(std::int64_t n) : n_(static_cast<size_t>(n)), rows_(n_ * n_, nullptr) {}
  Block(const Block& other) : n_(other.n_), rows_(n_ * n_, nullptr) {
    for (size_t row = 0; row < rows_.size(); ++row) {
      if (other.rows_[row] == nullptr) continue;
      std::memcpy(NewRow(row), other.rows_[row], n_ * sizeof(TsdfVoxel));
    }
  }
  Block& operator=(const Block&) = delete;

  // Row y + n z (n voxels along x), or nullptr when it was never written: all voxels unobserved.
  const TsdfVoxel* Row(size_t row) const { return rows_[row]; }
  TsdfVoxel& MutableVoxel(size_t row, size_t x) {
    TsdfVoxel* voxels = rows_[row] != nullptr ? rows_[row] : NewRow(row);
    return voxels[x];
  }
  size_t MemoryBytes() const {
    return rows_.capacity() * sizeof(TsdfVoxel*) +
           chunks_.size() * kRowsPerChunk * n_ * sizeof(TsdfVoxel);
  }

 private:
  static constexpr size_t kRowsPerChunk = 32;

  TsdfVoxel* NewRow(size_t row) {
    if (rows_in_last_chunk_ == kRowsPerChunk || chunks_.empty()) {
      // Value-initialised: all-zero voxels are {0.0f, 0.0f}, unobserved.
      chunks_.push_back(std::make_unique<TsdfVoxel[]>(kRowsPerChunk * n_));
      rows_in_last_chunk_ = 0;
    }
    rows_[row] = chunks_.back().get() + rows_in_last_chunk_ * n_;
    ++rows_in_last_chunk_;
    return rows_[row];
  }

  size_t n_;
  std::vector<TsdfVoxel*> rows_;  // into chunks_; nullptr: never written
  std::vector<std::unique_ptr<TsdfVoxel[]>> chunks_;
  size_t rows_in_last_chunk_ = 0;
};

TsdfMap::~TsdfMap() = default;

// A moved-from map is empty (with its config), not a map whose count disagrees with its blocks.
TsdfMap::TsdfMap(TsdfMap&& other) noexcept
    : config_(other.config_),
      blocks_(std::move(other.blocks_)),
      num_observed_voxels_(std::exchange(other.num_observed_voxels_, 0)) {
  other.blocks_.clear();
}

TsdfMap& TsdfMap::operator=(TsdfMap&& other) noexcept {
  if (this != &other) {
    config_ = other.config_;
    blocks_ = std::move(other.blocks_);
    other.blocks_.clear();
    num_observed_voxels_ = std::exchange(other.num_observed_voxels_, 0);
  }
  return *this;
}

TsdfMap::TsdfMap(const TsdfMap& other)
    : config_(other.config_), num_observed_voxels_(other.num_observed_voxels_) {
  blocks_.reserve(other.blocks_.size());
  for (const auto& [index, block] : other.blocks_) {
    blocks_.emplace(index, std::make_unique<Block>(*block));
  }
}

TsdfMap& TsdfMap::operator=(const TsdfMap& other) {
  if (this != &other) {
    TsdfMap copy(other);
    *this = std::move(copy);
  }
  return *this;
}

TsdfMap::TsdfMap(const TsdfConfig& config) : config_(config) {
  config::CheckConfig(config_, "TsdfConfig");
}

TsdfMap::Index3 TsdfMap::GlobalVoxelIndex(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d scaled = p_W / config_.voxel_size_m;
  return Index3(static_cast<std::int64_t>(std::floor(scaled.x())),
                static_cast<std::int64_t>(std::floor(scaled.y())),
                static_cast<std::int64_t>(std::floor(scaled.z())));
}

TsdfMap::Index3 TsdfMap::BlockIndexOf(const Index3& voxel_index) const {
  const std::int64_t n = config_.block_size_voxels;
  return Index3(FloorDiv(voxel_index.x(), n), FloorDiv(voxel_index.y(), n),
                FloorDiv(voxel_index.z(), n));
}

TsdfMap::RowIndex TsdfMap::RowInBlock(const Index3& voxel_index, const Index3& block_index) const {
  const std::int64_t n = config_.block_size_voxels;
  const Index3 local = voxel_index - n * block_index;
  NBV_DCHECK(local.minCoeff() >= 0 && local.maxCoeff() < n);
  return {static_cast<size_t>(local.y() + n * local.z()), static_cast<size_t>(local.x())};
}

const TsdfVoxel* TsdfMap::FindVoxel(const Index3& voxel_index) const {
  const Index3 block_index = BlockIndexOf(voxel_index);
  const auto it = blocks_.find(block_index);
  if (it == blocks_.end()) return nullptr;
  const RowIndex at = RowInBlock(voxel_index, block_index);
  const TsdfVoxel* row = it->second->Row(at.row);
  return row == nullptr ? nullptr : row + at.x;
}

TsdfIntegrationSummary TsdfMap::Integrate(const std::vector<Eigen::Vector3d>& points_W,
                                          const Pose& T_W_C) {
  TsdfIntegrationSummary summary;
  if (points_W.empty()) return summary;
  const Eigen::Vector3d origin_W = T_W_C.translation();
  if (!IsSane(origin_W)) {
    summary.pose_valid = false;
    return summary;
  }

  const double voxel_size = config_.voxel_size_m;
  const double inv_voxel_size = 1.0 / voxel_size;
  const double truncation = config_.truncation_m();
  const bool dropoff = config_.weight_dropoff && truncation > voxel_size;
  const float max_weight = static_cast<float>(config_.max_weight);
  const std::int64_t n = config_.block_size_voxels;

  // Consecutive voxels along a ray are mostly in one block: remember the last one.
  Index3 cached_block_index = Index3::Zero();
  Block* cached_block = nullptr;
  // One ray's walk through its band and the voxels' signed distances (reused from ray to ray).
  std::vector<Index3> band;
  std::vector<double> sdfs;

  for (const Eigen::Vector3d& p_W : points_W) {
    if (!IsSane(p_W)) {
      ++summary.num_points_non_finite;
      continue;
    }
    const Eigen::Vector3d ray_W = p_W - origin_W;
    const double range = ray_W.norm();
    if (!(range > 0.0) || range > config_.max_range_m) {
      ++summary.num_points_out_of_range;
      continue;
    }
    ++summary.num_points_integrated;
    const Eigen::Vector3d dir_W = ray_W / range;

    // The band [range - truncation, range + truncation] along the ray, in voxel units, never
    // behind the camera centre.
    const Eigen::Vector3d start_v =
        (origin_W + std::max(range - truncation, 0.0) * dir_W) * inv_voxel_size;
    const Eigen::Vector3d end_v = (origin_W + (range + truncation) * dir_W) * inv_voxel_size;

    // Voxel walk (Amanatides-Woo): the number of steps along each axis is fixed up front, so the
    // walk ends in the voxel of end_v whatever the rounding of the crossing parameters.
    Index3 voxel(static_cast<std::int64_t>(std::floor(start_v.x())),
                 static_cast<std::int64_t>(std::floor(start_v.y())),
                 static_cast<std::int64_t>(std::floor(start_v.z())));
    const Index3 end_voxel(static_cast<std::int64_t>(std::floor(end_v.x())),
                           static_cast<std::int64_t>(std::floor(end_v.y())),
                           static_cast<std::int64_t>(std::floor(end_v.z())));
    const Eigen::Vector3d delta_v = end_v - start_v;
    std::array<std::int64_t, 3> step{};
    std::array<std::int64_t, 3> remaining{};
    std::array<double, 3> t_max{};
    std::array<double, 3> t_delta{};
    for (int k = 0; k < 3; ++k) {
      remaining[k] = std::abs(end_voxel[k] - voxel[k]);
      step[k] = end_voxel[k] >= voxel[k] ? 1 : -1;
      if (remaining[k] == 0 || delta_v[k] == 0.0) {
        t_max[k] = t_delta[k] = std::numeric_limits<double>::infinity();
        continue;
      }
      const double boundary = static_cast<double>(voxel[k] + (step[k] > 0 ? 1 : 0));
      t_max[k] = (boundary - start_v[k]) / delta_v[k];
      t_delta[k] = 1.0 / std::abs(delta_v[k]);
    }

    // The walk first, then the updates: the walk's branches (which axis steps next) no longer
    // wait on each voxel's square root, and the voxels' distances and averages, independent of
    // one another, overlap. The same voxels are updated in the same order with the same
    // arithmetic, so the map is the same bit for bit.
    band.clear();
    while (true) {
      band.push_back(voxel);
      // Step to the next voxel across the nearest boundary among the axes with steps left.
      int axis = -1;
      for (int k = 0; k < 3; ++k) {
        if (remaining[k] > 0 && (axis < 0 || t_max[k] < t_max[axis])) axis = k;
      }
      if (axis < 0) break;
      voxel[axis] += step[axis];
      t_max[axis] += t_delta[axis];
      --remaining[axis];
    }
    sdfs.resize(band.size());
    for (size_t i = 0; i < band.size(); ++i) {
      const Eigen::Vector3d center_W = (band[i].cast<double>().array() + 0.5).matrix() * voxel_size;
      sdfs[i] = range - (center_W - origin_W).norm();
    }
    for (size_t i = 0; i < band.size(); ++i) {
      const double sdf = sdfs[i];
      if (!(std::abs(sdf) <= truncation)) continue;
      double weight = 1.0;
      if (dropoff && sdf < -voxel_size) {
        weight *= (truncation + sdf) / (truncation - voxel_size);
      }
      if (!(weight > 0.0)) continue;
      const Index3 block_index = BlockIndexOf(band[i]);
      if (cached_block == nullptr || block_index != cached_block_index) {
        auto [it, inserted] = blocks_.try_emplace(block_index);
        if (inserted) {
          it->second = std::make_unique<Block>(n);
          ++summary.num_blocks_allocated;
        }
        cached_block_index = block_index;
        cached_block = it->second.get();
      }
      const RowIndex at = RowInBlock(band[i], block_index);
      TsdfVoxel& v = cached_block->MutableVoxel(at.row, at.x);
      const double old_weight = v.weight;
      if (old_weight == 0.0) ++num_observed_voxels_;
      const double new_distance =
          (old_weight * v.distance_m + weight * sdf) / (old_weight + weight);
      v.distance_m = static_cast<float>(std::clamp(new_distance, -truncation, truncation));
      v.weight = std::min(static_cast<float>(old_weight + weight), max_weight);
      ++summary.num_voxel_updates;
    }
  }
  return summary;
}

std::optional<TsdfVoxel> TsdfMap::Voxel(const Eigen::Vector3d& p_W) const {
  if (!IsSane(p_W)) return std::nullopt;
  const TsdfVoxel* v = FindVoxel(GlobalVoxelIndex(p_W));
  if (v == nullptr || !(v->weight > 0.0f)) return std::nullopt;
  return *v;
}

Eigen::Vector3d TsdfMap::VoxelCenter(const Eigen::Vector3d& p_W) const {
  NBV_CHECK_MSG(IsSane(p_W), "VoxelCenter needs a finite point");
  return (GlobalVoxelIndex(p_W).cast<double>().array() + 0.5).matrix() * config_.voxel_size_m;
}

size_t TsdfMap::MemoryBytes() const {
  size_t bytes = 0;
  for (const auto& [index, block] : blocks_) bytes += block->MemoryBytes();
  return bytes;
}

std::vector<TsdfMap::Index3> TsdfMap::BlockIndices() const {
  std::vector<Index3> indices;
  indices.reserve(blocks_.size());
  for (const auto& [index, block] : blocks_) indices.push_back(index);
  std::sort(indices.begin(), indices.end(), LexLess);
  return indices;
}

std::vector<ObservedTsdfVoxel> TsdfMap::ObservedVoxels() const {
  std::vector<ObservedTsdfVoxel> result;
  result.reserve(num_observed_voxels_);
  const std::int64_t n = config_.block_size_voxels;
  for (const Index3& block_index : BlockIndices()) {
    const Block& block = *blocks_.at(block_index);
    for (std::int64_t z = 0; z < n; ++z) {
      for (std::int64_t y = 0; y < n; ++y) {
        const TsdfVoxel* row = block.Row(static_cast<size_t>(y + n * z));
        if (row == nullptr) continue;
        for (std::int64_t x = 0; x < n; ++x) {
          if (!(row[x].weight > 0.0f)) continue;
          const Index3 voxel = n * block_index + Index3(x, y, z);
          result.push_back(
              {(voxel.cast<double>().array() + 0.5).matrix() * config_.voxel_size_m, row[x]});
        }
      }
    }
  }
  return result;
}

namespace {

// The difference quotient of the distance along axis j at voxel v (central where both neighbours
// are usable, one-sided where one is), or nullopt where neither is. `voxel_at` returns the usable
// voxel at an index or nullptr.
template <typename VoxelAt>
std::optional<double> Slope(const VoxelAt& voxel_at, const Eigen::Matrix<std::int64_t, 3, 1>& v,
                            int j) {
  Eigen::Matrix<std::int64_t, 3, 1> lo = v;
  Eigen::Matrix<std::int64_t, 3, 1> hi = v;
  lo[j] -= 1;
  hi[j] += 1;
  const TsdfVoxel* a = voxel_at(lo);
  const TsdfVoxel* b = voxel_at(hi);
  if (a != nullptr && b != nullptr) return 0.5 * (b->distance_m - a->distance_m);
  const TsdfVoxel* c = voxel_at(v);
  if (b != nullptr) return b->distance_m - c->distance_m;
  if (a != nullptr) return c->distance_m - a->distance_m;
  return std::nullopt;
}

// Outward unit normal (towards positive distance) at the zero crossing on the edge from voxel a
// to a + e_k (both usable): the slope along k across the edge, and along each other axis the
// mean of the slopes at the two voxels. Zero when the gradient vanishes.
template <typename VoxelAt>
Eigen::Vector3d EdgeNormal(const VoxelAt& voxel_at, const Eigen::Matrix<std::int64_t, 3, 1>& a,
                           int k) {
  Eigen::Matrix<std::int64_t, 3, 1> b = a;
  b[k] += 1;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  g[k] = voxel_at(b)->distance_m - voxel_at(a)->distance_m;
  for (int j = 0; j < 3; ++j) {
    if (j == k) continue;
    const std::optional<double> sa = Slope(voxel_at, a, j);
    const std::optional<double> sb = Slope(voxel_at, b, j);
    if (sa && sb) {
      g[j] = 0.5 * (*sa + *sb);
    } else if (sa || sb) {
      g[j] = sa ? *sa : *sb;
    }
  }
  const double norm = g.norm();
  return norm > 0.0 && std::isfinite(norm) ? Eigen::Vector3d(g / norm) : Eigen::Vector3d::Zero();
}

}  // namespace

PointCloud TsdfMap::ExtractSurface() const {
  PointCloud surface_W;
  const std::int64_t n = config_.block_size_voxels;
  const double voxel_size = config_.voxel_size_m;
  const float min_weight = std::max(static_cast<float>(config_.min_weight_for_surface),
                                    std::numeric_limits<float>::denorm_min());
  const double max_jump = kMaxSurfaceJumpVoxels * voxel_size;
  const auto usable = [min_weight](const TsdfVoxel& v) { return v.weight >= min_weight; };

  for (const Index3& block_index : BlockIndices()) {
    const Block& block = *blocks_.at(block_index);
    // The usable voxel at `local` (block coordinates, may step one voxel outside the block), or
    // nullptr.
    const auto voxel_at = [&](const Index3& local) -> const TsdfVoxel* {
      const TsdfVoxel* v = nullptr;
      if ((local.array() >= 0).all() && (local.array() < n).all()) {
        const TsdfVoxel* row = block.Row(static_cast<size_t>(local.y() + n * local.z()));
        v = row == nullptr ? nullptr : row + local.x();
      } else {
        v = FindVoxel(n * block_index + local);
      }
      return v != nullptr && usable(*v) ? v : nullptr;
    };
    // The blocks across the +x, +y and +z faces, for the voxels on those faces.
    std::array<const Block*, 3> next_blocks{};
    for (int k = 0; k < 3; ++k) {
      Index3 next = block_index;
      next[k] += 1;
      const auto it = blocks_.find(next);
      next_blocks[k] = it == blocks_.end() ? nullptr : it->second.get();
    }
    for (std::int64_t z = 0; z < n; ++z) {
      for (std::int64_t y = 0; y < n; ++y) {
        const TsdfVoxel* row = block.Row(static_cast<size_t>(y + n * z));
        if (row == nullptr) continue;
        // The rows at y + 1 and z + 1 (nullptr: unobserved), and the first voxel of this row in
        // the +x block.
        const TsdfVoxel* row_y = nullptr;
        if (y + 1 < n) {
          row_y = block.Row(static_cast<size_t>(y + 1 + n * z));
        } else if (next_blocks[1] != nullptr) {
          row_y = next_blocks[1]->Row(static_cast<size_t>(n * z));
        }
        const TsdfVoxel* row_z = nullptr;
        if (z + 1 < n) {
          row_z = block.Row(static_cast<size_t>(y + n * (z + 1)));
        } else if (next_blocks[2] != nullptr) {
          row_z = next_blocks[2]->Row(static_cast<size_t>(y));
        }
        const TsdfVoxel* row_x_next = next_blocks[0] == nullptr
                                          ? nullptr
                                          : next_blocks[0]->Row(static_cast<size_t>(y + n * z));
        for (std::int64_t x = 0; x < n; ++x) {
          const TsdfVoxel& a = row[x];
          if (!usable(a)) continue;
          const std::array<const TsdfVoxel*, 3> neighbours{
              x + 1 < n ? &row[x + 1] : (row_x_next == nullptr ? nullptr : &row_x_next[0]),
              row_y == nullptr ? nullptr : &row_y[x], row_z == nullptr ? nullptr : &row_z[x]};
          for (int k = 0; k < 3; ++k) {
            const TsdfVoxel* b = neighbours[k];
            if (b == nullptr || !usable(*b)) continue;
            const double da = a.distance_m;
            const double db = b->distance_m;
            if ((da >= 0.0) == (db >= 0.0)) continue;
            if (std::abs(da - db) > max_jump) continue;
            const double fraction = da / (da - db);  // in [0, 1]: the signs differ
            Eigen::Vector3d p_W =
                ((n * block_index + Index3(x, y, z)).cast<double>().array() + 0.5).matrix() *
                voxel_size;
            p_W[k] += fraction * voxel_size;
            surface_W.points.push_back(p_W);
            surface_W.normals.push_back(EdgeNormal(voxel_at, Index3(x, y, z), k));
          }
        }
      }
    }
  }
  return surface_W;
}

}  // namespace nbv::mapping
