#include "core/motion/map_collision.h"
#include "core/motion/validity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "core/mapping/occupancy_map.h"
#include "core/mapping/occupied_voxels.h"

namespace nbv::motion {
namespace {

const std::string kModels = std::string(NBV_SOURCE_DIR) + "/models/ur5e/";
constexpr double kResolutionM = 0.01;
// An occupied cell counts as its circumscribed sphere.
const double kCellRadiusM = 0.5 * std::sqrt(3.0) * kResolutionM;

// At q = 0 the static arm lies along world +x at z = 1.0225. Its upper-arm cylinder (radius
// 0.054 m, 0.31 m long) has its axis along world x through y = 0.138, z = 1.0225 and spans
// x in [0.0575, 0.3675]; at x = 0.215 no other shape is within 0.15 m.
constexpr double kUpperArmY = 0.138;
constexpr double kUpperArmZ = 1.0225;
constexpr double kUpperArmRadius = 0.054;
constexpr int kUpperArmCellX = 21;  // cell centre x = 0.215

const RobotModel& StaticArm() {
  static const RobotModel robot =
      RobotModel::Load(kModels + "static_mount.urdf", kModels + "ur5e.urdf");
  return robot;
}

const RobotModel& GantryArm() {
  static const RobotModel robot =
      RobotModel::Load(kModels + "retractable_mount.urdf", kModels + "ur5e.urdf");
  return robot;
}

Eigen::VectorXd Zero(const RobotModel& robot) { return Eigen::VectorXd::Zero(robot.num_dofs()); }

Eigen::VectorXd RandomJoints(const RobotModel& robot, Rng& rng) {
  Eigen::VectorXd q(robot.num_dofs());
  for (int i = 0; i < robot.num_dofs(); ++i) {
    q[i] = rng.Uniform(robot.lower_limit(i), robot.upper_limit(i));
  }
  return q;
}

double CellCentre(int i) { return (i + 0.5) * kResolutionM; }

// Every occupied cell counts, also an isolated one (the cell-geometry tests use single cells).
MapCollisionConfig EveryCell() {
  MapCollisionConfig config;
  config.min_occupied_neighbors = 0;
  return config;
}

bool CollidesWith(const RobotModel& robot, const std::vector<Eigen::Vector3i>& cells,
                  const Eigen::VectorXd& q, double padding_m = 0.0) {
  MapCollisionConfig config = EveryCell();
  config.padding_m = padding_m;
  const MapCollisionChecker checker(robot, VoxelSet::FromCells(kResolutionM, cells), config);
  return checker.InCollision(q);
}

// Distance from the centre of cell (kUpperArmCellX, j, k) to the upper-arm cylinder's surface at
// q = 0 (negative inside).
double UpperArmDistance(int j, int k) {
  return std::hypot(CellCentre(j) - kUpperArmY, CellCentre(k) - kUpperArmZ) - kUpperArmRadius;
}

// A wall of cells x = const, y in [-0.5, 0.5], z in [0.5, 1.5].
std::vector<Eigen::Vector3i> WallAtX(int cell_x) {
  std::vector<Eigen::Vector3i> cells;
  for (int k = 50; k <= 150; ++k) {
    for (int j = -50; j <= 50; ++j) cells.emplace_back(cell_x, j, k);
  }
  return cells;
}

// --- Independent brute-force reference: every cell against every moving shape ---------------

double DistanceToShape(const RobotShape& shape, const Pose& T_W_L, const Eigen::Vector3d& p_W,
                       double padding) {
  const Eigen::Vector3d p = (T_W_L * shape.T_L_S).inverse() * p_W;
  switch (shape.type) {
    case RobotShape::Type::kBox: {
      const Eigen::Vector3d half = 0.5 * shape.size + Eigen::Vector3d::Constant(padding);
      return (p.cwiseAbs() - half).cwiseMax(0.0).norm();
    }
    case RobotShape::Type::kCylinder: {
      const double radial = std::hypot(p.x(), p.y()) - (shape.size.x() + padding);
      const double axial = std::abs(p.z()) - (0.5 * shape.size.y() + padding);
      return Eigen::Vector2d(std::max(radial, 0.0), std::max(axial, 0.0)).norm();
    }
    case RobotShape::Type::kSphere:
      return std::max(0.0, p.norm() - (shape.size.x() + padding));
  }
  return 0.0;
}

bool BruteForceCollides(const RobotModel& robot, const std::vector<Eigen::Vector3i>& cells,
                        const Eigen::VectorXd& q, double padding) {
  const std::vector<Pose> poses = robot.LinkPoses(q);
  const std::vector<RobotLink>& links = robot.links();
  for (size_t l = 0; l < links.size(); ++l) {
    bool moves = false;
    for (int a = static_cast<int>(l); a >= 0; a = links[static_cast<size_t>(a)].parent) {
      moves = moves || links[static_cast<size_t>(a)].dof >= 0;
    }
    if (!moves) continue;
    for (const RobotShape& shape : links[l].collisions) {
      for (const Eigen::Vector3i& c : cells) {
        const Eigen::Vector3d centre_W = ((c.cast<double>().array() + 0.5) * kResolutionM).matrix();
        if (DistanceToShape(shape, poses[l], centre_W, padding) <= kCellRadiusM) return true;
      }
    }
  }
  return false;
}

// 200 cells drawn uniformly from x, y in [-0.9, 0.9) m and z in [0, 1.8) m around the arm.
std::vector<Eigen::Vector3i> RandomCells(Rng& rng) {
  std::vector<Eigen::Vector3i> cells;
  for (int n = 0; n < 200; ++n) {
    cells.emplace_back(static_cast<int>(std::floor(rng.Uniform(-90, 90))),
                       static_cast<int>(std::floor(rng.Uniform(-90, 90))),
                       static_cast<int>(std::floor(rng.Uniform(0, 180))));
  }
  return cells;
}

// --- Tests -----------------------------------------------------------------------------------

TEST(MapCollisionTest, NameIsOccupancyMap) {
  const MapCollisionChecker checker(StaticArm(), VoxelSet());
  EXPECT_EQ(checker.name(), "occupancy map");
}

// Static mount: 14 primitives, less the pole and the arm base fixed on it. Gantry: 20, less the
// two rails of the gantry frame (the carriage, trolley and extension move with x, y, z).
TEST(MapCollisionTest, ChecksThePrimitivesOfLinksThatMoveWithSomeDof) {
  EXPECT_EQ(MapCollisionChecker(StaticArm(), VoxelSet()).num_shapes(), 12);
  EXPECT_EQ(MapCollisionChecker(GantryArm(), VoxelSet()).num_shapes(), 18);
}

TEST(MapCollisionTest, EmptySetNeverCollides) {
  const MapCollisionChecker checker(StaticArm(), VoxelSet());
  Rng rng(1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd q = RandomJoints(StaticArm(), rng);
    ASSERT_FALSE(checker.InCollision(q)) << q.transpose();
  }
}

TEST(MapCollisionTest, CellCutByTheUpperArmCylinderCollides) {
  // Centre (0.215, 0.135, 1.075): 1.4 mm inside the surface, the cube [1.07, 1.08] in z holds it.
  ASSERT_LT(UpperArmDistance(13, 107), 0.0);
  EXPECT_TRUE(CollidesWith(StaticArm(), {{kUpperArmCellX, 13, 107}}, Zero(StaticArm())));
}

TEST(MapCollisionTest, CellWithinTheCircumscribedRadiusOfTheCylinderCollides) {
  // Centre (0.215, 0.135, 1.085): 8.57 mm from the surface < sqrt(3)/2 cm = 8.66 mm.
  const double d = UpperArmDistance(13, 108);
  ASSERT_GT(d, 0.0085);
  ASSERT_LT(d, kCellRadiusM);
  EXPECT_TRUE(CollidesWith(StaticArm(), {{kUpperArmCellX, 13, 108}}, Zero(StaticArm())));
}

TEST(MapCollisionTest, CellJustBeyondTheCircumscribedRadiusOfTheCylinderIsFree) {
  // Centre (0.215, 0.145, 1.085): 8.89 mm from the surface > 8.66 mm.
  const double d = UpperArmDistance(14, 108);
  ASSERT_GT(d, kCellRadiusM);
  ASSERT_LT(d, 0.009);
  EXPECT_FALSE(CollidesWith(StaticArm(), {{kUpperArmCellX, 14, 108}}, Zero(StaticArm())));
  EXPECT_FALSE(CollidesWith(StaticArm(), {{kUpperArmCellX, 13, 109}}, Zero(StaticArm())));
}

// A cross-section of cells around the upper arm: each collides exactly when its centre lies within
// the circumscribed radius of the surface, so every cell whose cube overlaps the cylinder does.
TEST(MapCollisionTest, CrossSectionFollowsTheCircumscribedSphereRule) {
  int num_colliding = 0;
  for (int k = 92; k <= 112; ++k) {
    for (int j = 4; j <= 24; ++j) {
      const double d = UpperArmDistance(j, k);
      // The cube [y0, y1] x [z0, z1] overlaps the circle iff its nearest point is within R.
      const double ny = std::clamp(kUpperArmY, j * kResolutionM, (j + 1) * kResolutionM);
      const double nz = std::clamp(kUpperArmZ, k * kResolutionM, (k + 1) * kResolutionM);
      const bool overlaps = std::hypot(ny - kUpperArmY, nz - kUpperArmZ) <= kUpperArmRadius;
      const bool collides = CollidesWith(StaticArm(), {{kUpperArmCellX, j, k}}, Zero(StaticArm()));
      EXPECT_EQ(collides, d <= kCellRadiusM) << "cell y " << j << " z " << k << ", distance " << d;
      EXPECT_TRUE(!overlaps || collides) << "overlapping cell y " << j << " z " << k;
      num_colliding += collides ? 1 : 0;
    }
  }
  // About pi (5.4 + 0.87)^2 cells of 1 cm^2.
  EXPECT_GT(num_colliding, 100);
  EXPECT_LT(num_colliding, 150);
}

TEST(MapCollisionTest, PaddingGrowsTheContactDistanceOfACylinder) {
  // Centre (0.215, 0.135, 1.105): 2.86 cm above the surface.
  const std::vector<Eigen::Vector3i> cell = {{kUpperArmCellX, 13, 110}};
  const double gap = UpperArmDistance(13, 110) - kCellRadiusM;
  ASSERT_NEAR(gap, 0.0199, 1e-4);
  EXPECT_FALSE(CollidesWith(StaticArm(), cell, Zero(StaticArm()), 0.0));
  EXPECT_FALSE(CollidesWith(StaticArm(), cell, Zero(StaticArm()), gap - 0.001));
  EXPECT_TRUE(CollidesWith(StaticArm(), cell, Zero(StaticArm()), gap + 0.001));
}

TEST(MapCollisionTest, WallThroughTheArmCollidesAndTwentyCentimetresBeyondItDoesNot) {
  // At q = 0 the forearm crosses x = 0.505; the farthest point of the arm (the wrist cylinders and
  // the camera) is at x = 0.8172 + 0.045 = 0.862.
  EXPECT_TRUE(CollidesWith(StaticArm(), WallAtX(50), Zero(StaticArm())));
  EXPECT_FALSE(CollidesWith(StaticArm(), WallAtX(106), Zero(StaticArm())))
      << "wall cells centred at x = 1.065, 20 cm beyond the arm";
  EXPECT_TRUE(CollidesWith(StaticArm(), WallAtX(106), Zero(StaticArm()), 0.2))
      << "20 cm of padding reaches the wall again";
}

TEST(MapCollisionTest, CellsOfThePoleAndTheArmBaseOnItDoNotCount) {
  // The pole's surface (0.1 x 0.1 x 0.82 m box on the floor) and the inside of the arm's base
  // cylinder (z in [0.84, 0.95], radius 0.075) below the shoulder's reach.
  std::vector<Eigen::Vector3i> cells;
  for (int k = 2; k < 84; ++k) {
    for (int i = -5; i < 5; ++i) {
      cells.emplace_back(i, -5, k);
      cells.emplace_back(i, 4, k);
      cells.emplace_back(-5, i, k);
      cells.emplace_back(4, i, k);
    }
  }
  for (int k = 84; k < 92; ++k) {
    for (int j = -7; j < 7; ++j) {
      for (int i = -7; i < 7; ++i) {
        if (std::hypot(CellCentre(i), CellCentre(j)) < 0.075) cells.emplace_back(i, j, k);
      }
    }
  }
  const Eigen::VectorXd up = (Eigen::VectorXd(6) << 0, -M_PI / 2, 0, -M_PI / 2, 0, 0).finished();
  EXPECT_FALSE(CollidesWith(StaticArm(), cells, Zero(StaticArm())));
  EXPECT_FALSE(CollidesWith(StaticArm(), cells, up));
}

TEST(MapCollisionTest, CellsOfTheGantryFrameDoNotCountButTheCarriageDoes) {
  // The rail at y = 1.35 (z in [2.9, 2.98]) is fixed to the world; the carriage beam below it
  // (z in [2.27, 2.33], x within 5 cm of the x joint value) moves with it.
  std::vector<Eigen::Vector3i> rail;
  for (int i = -120; i < 120; ++i) rail.emplace_back(i, 135, 295);
  EXPECT_FALSE(CollidesWith(GantryArm(), rail, Zero(GantryArm())));
  Eigen::VectorXd q = Zero(GantryArm());
  const std::vector<Eigen::Vector3i> beam_cell = {{50, -100, 230}};  // (0.505, -0.995, 2.305)
  EXPECT_FALSE(CollidesWith(GantryArm(), beam_cell, q)) << "carriage at x = 0";
  q[GantryArm().DofIndex("x_move_joint")] = 0.5;
  EXPECT_TRUE(CollidesWith(GantryArm(), beam_cell, q)) << "carriage moved to x = 0.5";
}

// The trolley (0.2 x 0.2 x 0.06 m box, z in [2.21, 2.27]) at x = 0.3, y = 0: its +x face is at
// x = 0.4, its +y face at y = 0.1; no other shape is near x = 0.405 .. 0.425 at z = 2.235.
TEST(MapCollisionTest, BoxContactFollowsTheDistanceToTheBox) {
  Eigen::VectorXd q = Zero(GantryArm());
  q[GantryArm().DofIndex("x_move_joint")] = 0.3;
  const RobotModel& robot = GantryArm();
  EXPECT_TRUE(CollidesWith(robot, {{40, 0, 223}}, q)) << "centre 5 mm from the face";
  EXPECT_FALSE(CollidesWith(robot, {{41, 0, 223}}, q)) << "centre 15 mm from the face";
  EXPECT_TRUE(CollidesWith(robot, {{40, 10, 223}}, q)) << "7.1 mm from the edge";
  EXPECT_FALSE(CollidesWith(robot, {{40, 11, 223}}, q)) << "15.8 mm from the edge";
  EXPECT_TRUE(CollidesWith(robot, {{41, 0, 223}}, q, 0.01)) << "15 mm <= 8.66 + 10 mm";
  EXPECT_FALSE(CollidesWith(robot, {{42, 0, 223}}, q, 0.01)) << "25 mm > 18.66 mm";
}

// Pruning (per-shape boxes, early exit) must not change the answer: random cells near the arm
// against a brute-force test of every cell with every moving primitive.
TEST(MapCollisionTest, AgreesWithBruteForceOnRandomCellsAndJoints) {
  Rng rng(21);
  for (const double padding : {0.0, 0.03}) {
    int num_colliding = 0;
    for (int trial = 0; trial < 150; ++trial) {
      const std::vector<Eigen::Vector3i> cells = RandomCells(rng);
      const Eigen::VectorXd q = RandomJoints(StaticArm(), rng);
      const bool expected = BruteForceCollides(StaticArm(), cells, q, padding);
      ASSERT_EQ(CollidesWith(StaticArm(), cells, q, padding), expected)
          << "padding " << padding << ", q = " << q.transpose();
      num_colliding += expected ? 1 : 0;
    }
    EXPECT_GT(num_colliding, 10) << "too few colliding trials to mean anything";
    EXPECT_LT(num_colliding, 140) << "too few free trials to mean anything";
  }
}

// StateValidity hands the checkers the link poses it computed once: the answer is the one the
// checker gives from q alone, and the one StateValidity gives is their disjunction.
TEST(MapCollisionTest, GivenLinkPosesGiveTheSameAnswerAsTheJoints) {
  Rng rng(8);
  int num_colliding = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const std::vector<Eigen::Vector3i> cells = RandomCells(rng);
    const MapCollisionChecker checker(StaticArm(), VoxelSet::FromCells(kResolutionM, cells),
                                      EveryCell());
    ASSERT_TRUE(checker.UsesLinkPoses());
    StateValidity validity(StaticArm());
    validity.Add(&checker);
    const Eigen::VectorXd q = RandomJoints(StaticArm(), rng);
    const bool expected = checker.InCollision(q);
    ASSERT_EQ(checker.InCollisionAt(q, StaticArm().LinkPoses(q)), expected)
        << "q = " << q.transpose();
    ASSERT_EQ(validity.IsValid(q), !expected) << "q = " << q.transpose();
    num_colliding += expected ? 1 : 0;
  }
  EXPECT_GT(num_colliding, 10) << "too few colliding states to mean anything";
  EXPECT_LT(num_colliding, 140) << "too few free states to mean anything";
}

// Solid balls of cells (like fruits and leaf clusters) around the arm: blocks of the checker that
// are full, partly full and cut by the primitives' surfaces, where its block skips act.
TEST(MapCollisionTest, AgreesWithBruteForceOnDenseBlobsAndCountsTheSameTouchedCells) {
  Rng rng(5);
  int num_colliding = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Eigen::Vector3i> cells;
    for (int blob = 0; blob < 6; ++blob) {
      const Eigen::Vector3d centre(rng.Uniform(-60, 60), rng.Uniform(-60, 60),
                                   rng.Uniform(20, 140));
      const double radius = rng.Uniform(2.0, 9.0);
      const int reach = static_cast<int>(std::ceil(radius));
      for (int i = -reach; i <= reach; ++i) {
        for (int j = -reach; j <= reach; ++j) {
          for (int k = -reach; k <= reach; ++k) {
            if (Eigen::Vector3d(i, j, k).norm() > radius) continue;
            cells.emplace_back(static_cast<int>(std::floor(centre.x())) + i,
                               static_cast<int>(std::floor(centre.y())) + j,
                               static_cast<int>(std::floor(centre.z())) + k);
          }
        }
      }
    }
    const Eigen::VectorXd q = RandomJoints(StaticArm(), rng);
    const bool expected = BruteForceCollides(StaticArm(), cells, q, 0.0);
    ASSERT_EQ(CollidesWith(StaticArm(), cells, q), expected) << "trial " << trial;
    num_colliding += expected ? 1 : 0;

    // The cells the robot touches, one by one.
    int touched = 0;
    for (const Eigen::Vector3i& cell : VoxelSet::FromCells(kResolutionM, cells).Cells()) {
      touched += BruteForceCollides(StaticArm(), {cell}, q, 0.0) ? 1 : 0;
    }
    MapCollisionChecker checker(StaticArm(), VoxelSet::FromCells(kResolutionM, cells), EveryCell());
    ASSERT_EQ(checker.ClearCellsTouching(q), touched) << "trial " << trial;
    ASSERT_FALSE(checker.InCollision(q)) << "trial " << trial << ": a touched cell was kept";
  }
  EXPECT_GT(num_colliding, 5) << "too few colliding trials to mean anything";
  EXPECT_LT(num_colliding, 55) << "too few free trials to mean anything";
}

// --- With a real occupancy map ---------------------------------------------------------------

const Eigen::Vector3d kUpperArmCentre_W(0.2125, kUpperArmY, kUpperArmZ);

TEST(MapCollisionTest, NeverObservedSpaceIsFree) {
  mapping::OccupancyMap map;
  map.Insert({Eigen::Vector3d(-1.0, -1.0, 0.3)}, {}, Eigen::Vector3d(-1.5, -1.0, 0.3));
  ASSERT_EQ(map.State(kUpperArmCentre_W), mapping::CellState::kUnknown);
  const MapCollisionChecker checker(StaticArm(), mapping::OccupiedVoxels(map), EveryCell());
  ASSERT_EQ(checker.occupied().count(), 1u);
  EXPECT_FALSE(checker.InCollision(Zero(StaticArm())));
}

TEST(MapCollisionTest, ObservedFreeSpaceIsFree) {
  // Rays along +x through the whole arm to a wall at x = 1.5.
  mapping::OccupancyMap map;
  std::vector<Eigen::Vector3d> wall_W;
  for (double y = -0.1; y <= 0.35; y += 0.01) {
    for (double z = 0.8; z <= 1.2; z += 0.01) wall_W.emplace_back(1.5, y, z);
  }
  map.Insert(wall_W, {}, Eigen::Vector3d(-0.3, 0.12, 1.0));
  ASSERT_EQ(map.State(kUpperArmCentre_W), mapping::CellState::kFree);
  const MapCollisionChecker checker(StaticArm(), mapping::OccupiedVoxels(map));
  EXPECT_FALSE(checker.InCollision(Zero(StaticArm())));
}

TEST(MapCollisionTest, OccupiedMapCellInsideALinkCollides) {
  mapping::OccupancyMap map;
  map.Insert({kUpperArmCentre_W}, {}, Eigen::Vector3d(0.2125, 0.6, 1.0225));
  ASSERT_EQ(map.State(kUpperArmCentre_W), mapping::CellState::kOccupied);
  const MapCollisionChecker checker(StaticArm(), mapping::OccupiedVoxels(map), EveryCell());
  EXPECT_TRUE(checker.InCollision(Zero(StaticArm())));
  const Eigen::VectorXd turned = (Eigen::VectorXd(6) << M_PI, 0, 0, 0, 0, 0).finished();
  EXPECT_FALSE(checker.InCollision(turned)) << "the arm turned away to -x";
}

// The default speckle filter: a lone occupied cell (salt-and-pepper depth) is no obstacle, two
// touching cells are.
TEST(MapCollisionTest, IsolatedCellIsIgnoredByDefaultButTwoTouchingCellsCount) {
  mapping::OccupancyMap map;
  map.Insert({kUpperArmCentre_W}, {}, Eigen::Vector3d(0.2125, 0.6, 1.0225));
  const MapCollisionChecker lone(StaticArm(), mapping::OccupiedVoxels(map));
  EXPECT_EQ(lone.occupied().count(), 0u);
  EXPECT_FALSE(lone.InCollision(Zero(StaticArm())));
  map.Insert({kUpperArmCentre_W + Eigen::Vector3d(0.01, 0.0, 0.01)}, {},
             Eigen::Vector3d(0.2225, 0.6, 1.0325));
  const MapCollisionChecker pair(StaticArm(), mapping::OccupiedVoxels(map));
  EXPECT_EQ(pair.occupied().count(), 2u) << "diagonal neighbours count among the 26";
  EXPECT_TRUE(pair.InCollision(Zero(StaticArm())));
}

// The arm's own start: cells it touches at q are dropped, others stay, and q becomes free.
TEST(MapCollisionTest, ClearCellsTouchingDropsOnlyTheCellsTheRobotTouchesAtQ) {
  mapping::OccupancyMap map;
  map.Insert({kUpperArmCentre_W}, {}, Eigen::Vector3d(0.2125, 0.6, 1.0225));
  map.Insert({Eigen::Vector3d(0.2125, 0.6, 1.5)}, {}, Eigen::Vector3d(0.2125, 0.6, 2.0));
  MapCollisionChecker checker(StaticArm(), mapping::OccupiedVoxels(map), EveryCell());
  ASSERT_EQ(checker.occupied().count(), 2u);
  ASSERT_TRUE(checker.InCollision(Zero(StaticArm())));
  EXPECT_EQ(checker.ClearCellsTouching(Zero(StaticArm())), 1);
  EXPECT_EQ(checker.occupied().count(), 1u) << "the cell 0.5 m above the arm stays";
  EXPECT_FALSE(checker.InCollision(Zero(StaticArm())));
  EXPECT_EQ(checker.ClearCellsTouching(Zero(StaticArm())), 0);
}

TEST(MapCollisionConfigTest, NegativePaddingAborts) {
  MapCollisionConfig config;
  config.padding_m = -0.01;
  EXPECT_DEATH(MapCollisionChecker(StaticArm(), VoxelSet(), config), "padding_m");
}

TEST(MapCollisionDeathTest, WrongNumberOfJointsAborts) {
  const MapCollisionChecker checker(StaticArm(), VoxelSet());
  EXPECT_DEATH(checker.InCollision(Eigen::VectorXd::Zero(9)), "wrong size");
}

}  // namespace
}  // namespace nbv::motion
