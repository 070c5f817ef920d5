#include "core/mapping/internal/roi_index.h"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace nbv::mapping::internal {

void RoiIndex::Build(std::vector<CellKey> keys,
                     const std::function<Eigen::Vector3d(const CellKey&)>& center) {
  buckets_.clear();
  centers_W_.clear();
  auto bucket_of = [](const CellKey& k) {
    return ((std::uint64_t{k.x} >> 3) << 26) | ((std::uint64_t{k.y} >> 3) << 13) | (k.z >> 3u);
  };
  std::sort(keys.begin(), keys.end(), [&](const CellKey& a, const CellKey& b) {
    const std::uint64_t ba = bucket_of(a);
    const std::uint64_t bb = bucket_of(b);
    return ba != bb ? ba < bb : a < b;
  });
  centers_W_.reserve(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    if (i == 0 || bucket_of(keys[i]) != bucket_of(keys[i - 1])) {
      buckets_.push_back({Eigen::AlignedBox3d(), centers_W_.size(), centers_W_.size()});
    }
    centers_W_.push_back(center(keys[i]));
    buckets_.back().box_W.extend(centers_W_.back());
    buckets_.back().end = centers_W_.size();
  }
}

double RoiIndex::NearestSquaredDistance(const Eigen::Vector3d& p_W, double radius_m) const {
  double best2 = radius_m * radius_m;
  if (buckets_.empty()) return best2;
  // The bucket nearest to p first, for a small bound; then the others it does not exclude.
  size_t nearest = 0;
  double nearest2 = std::numeric_limits<double>::infinity();
  for (size_t b = 0; b < buckets_.size(); ++b) {
    const double d2 = buckets_[b].box_W.squaredExteriorDistance(p_W);
    if (d2 < nearest2) {
      nearest2 = d2;
      nearest = b;
    }
  }
  if (nearest2 >= best2) return best2;
  Scan(buckets_[nearest], p_W, &best2);
  for (size_t b = 0; b < buckets_.size(); ++b) {
    if (b == nearest || buckets_[b].box_W.squaredExteriorDistance(p_W) >= best2) continue;
    Scan(buckets_[b], p_W, &best2);
  }
  return best2;
}

void RoiIndex::Scan(const Bucket& bucket, const Eigen::Vector3d& p_W, double* best2) const {
  for (size_t i = bucket.begin; i < bucket.end; ++i) {
    *best2 = std::min(*best2, (centers_W_[i] - p_W).squaredNorm());
  }
}

}  // namespace nbv::mapping::internal
