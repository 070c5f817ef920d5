#include "core/common/eigen_blocking.h"

#include <Eigen/Core>

namespace nbv {

void PinEigenBlocking() {
  Eigen::setCpuCacheSizes(kPinnedEigenCaches.l1, kPinnedEigenCaches.l2, kPinnedEigenCaches.l3);
}

EigenCacheSizes EigenCacheSizesInUse() {
  return {Eigen::l1CacheSize(), Eigen::l2CacheSize(), Eigen::l3CacheSize()};
}

}  // namespace nbv
