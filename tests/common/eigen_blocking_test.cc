#include "core/common/eigen_blocking.h"

#include <gtest/gtest.h>

#include <cstring>

#include <Eigen/Core>

#include "core/common/rng.h"

namespace nbv {
namespace {

bool SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

Eigen::MatrixXd RandomMatrix(int rows, int cols, Rng& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.Uniform(-1.0, 1.0);
  return m;
}

TEST(EigenBlockingTest, PinSetsTheFixedSizesWhateverWasSetBefore) {
  Eigen::setCpuCacheSizes(1024, 2048, 4096);
  PinEigenBlocking();
  const EigenCacheSizes in_use = EigenCacheSizesInUse();
  EXPECT_EQ(in_use.l1, kPinnedEigenCaches.l1);
  EXPECT_EQ(in_use.l2, kPinnedEigenCaches.l2);
  EXPECT_EQ(in_use.l3, kPinnedEigenCaches.l3);
}

// Why the pin exists: the same product, planned for other caches, sums its terms in another order.
// If this ever fails, Eigen no longer sizes its blocks from the caches, and the pin is moot.
TEST(EigenBlockingTest, AProductsBitsDependOnTheCachesEigenPlansFor) {
  Rng rng(7);
  const Eigen::MatrixXd a = RandomMatrix(64, 3000, rng);
  const Eigen::MatrixXd b = RandomMatrix(3000, 64, rng);
  PinEigenBlocking();
  const Eigen::MatrixXd pinned = a * b;
  Eigen::setCpuCacheSizes(4 * 1024, 16 * 1024, 64 * 1024);
  const Eigen::MatrixXd small_caches = a * b;
  PinEigenBlocking();
  const Eigen::MatrixXd pinned_again = a * b;
  EXPECT_TRUE(SameBits(pinned, pinned_again)) << "a product must repeat under the same sizes";
  EXPECT_FALSE(SameBits(pinned, small_caches))
      << "the product came out bit for bit the same for 4 KiB / 16 KiB / 64 KiB caches";
  EXPECT_TRUE(pinned.isApprox(small_caches, 1e-12)) << "the two must differ by rounding only";
}

}  // namespace
}  // namespace nbv
