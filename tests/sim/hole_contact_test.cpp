// The analytic plate-with-bore contacts (src/sim/hole_contact.hpp) against closed-form
// geometry: a cylinder's face over the top face, its side on the bore, its side on the
// hole's edge, a face over the hole, and nothing where there is no plate. Distances are
// those of the true (margin-rounded) surfaces.

#include "sim/hole_contact.hpp"
#include "sim/hole_distances.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <limits>
#include <random>

namespace quatasc::sim::detail {
namespace {

constexpr double kR = 0.01115, kA = 0.01915, kT = 0.004, kM = 1e-4;  // the e-stop's plate
constexpr double kr = 0.011, kh = 0.010;                             // the button's body (half-length)
constexpr double kThreshold = 5e-4;
constexpr double kMergeRadius = 5e-4;  // the scene's contact_breaking_threshold_m: the manifold's merge radius

btTransform cylinder_at(const btVector3& centre, double tilt_about_y = 0.0) {
  btTransform X;
  X.setIdentity();
  X.setBasis(btMatrix3x3(btQuaternion(btVector3(0, 1, 0), tilt_about_y)));
  X.setOrigin(centre);
  return X;
}

struct Found {
  PlateContact c[8];
  int n = 0;
};

Found contacts(const HolePlateShape& plate, const btTransform& X, double r = kr, double h = kh) {
  Found f;
  f.n = cylinder_plate_contacts(plate, X, r, h, kM, kThreshold, kMergeRadius, f.c, 8);
  for (int i = 1; i < f.n; ++i) EXPECT_LE(f.c[i - 1].distance, f.c[i].distance) << "not deepest first";
  for (int i = 0; i < f.n; ++i) {
    EXPECT_NEAR(f.c[i].normal.length(), 1.0, 1e-12);
    EXPECT_LT(f.c[i].distance, kThreshold);
  }
  return f;
}

TEST(HoleContact, FlatFaceOverThePlateRestsOnFourFixedRimPoints) {
  const HolePlateShape plate(kR, kA, kT, kM);
  // A wide face (the head, r = 15 mm) 0.05 mm above the top face, centred on the hole.
  const Found f = contacts(plate, cylinder_at(btVector3(0, 0, 0.006 + 5e-5)), 0.015, 0.006);
  ASSERT_EQ(f.n, 4);
  for (int i = 0; i < f.n; ++i) {
    EXPECT_NEAR(f.c[i].distance, 5e-5, 1e-12);
    EXPECT_NEAR(f.c[i].normal.z(), 1.0, 1e-12);
    EXPECT_NEAR(f.c[i].on_plate.z(), 0.0, 1e-12);
    EXPECT_NEAR(std::hypot(f.c[i].on_plate.x(), f.c[i].on_plate.y()), 0.015 - kM, 1e-12);
  }
}

TEST(HoleContact, SideOnTheBoreTouchesTopAndBottomEdges) {
  const HolePlateShape plate(kR, kA, kT, kM);
  // The body through the bore, 0.2 mm off the axis along +x: 0.05 mm into the bore wall.
  const double e = 2e-4;
  const Found f = contacts(plate, cylinder_at(btVector3(e, 0, 0.002)));
  ASSERT_GE(f.n, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(f.c[i].distance, (kR - kr) - e, 1e-9);
    EXPECT_NEAR(f.c[i].normal.x(), -1.0, 1e-9);  // the bore pushes the button back to the axis
    EXPECT_NEAR(f.c[i].on_plate.x(), kR, 1e-6);
  }
  EXPECT_NE(f.c[0].on_plate.z() < -kT / 2, f.c[1].on_plate.z() < -kT / 2) << "one at each edge";
}

TEST(HoleContact, TiltedSideOnTheEdgeHasTheCylindersNormal) {
  const HolePlateShape plate(kR, kA, kT, kM);
  // Axis tilted 36 deg about y, its side 1 mm above the tip through the edge point
  // (R, 0, 0), 0.1 mm deep (the tip's rim then hangs in the bore, as in the rim scene).
  const double tilt = 36 * M_PI / 180;
  const btVector3 u(std::sin(tilt), 0, std::cos(tilt));
  const btVector3 radial(std::cos(tilt), 0, -std::sin(tilt));  // from the axis to the edge point
  const double depth = 1e-4;
  const btVector3 centre = btVector3(kR, 0, 0) - (kr - depth) * radial + (kh - 0.001) * u;
  const Found f = contacts(plate, cylinder_at(centre, tilt));
  ASSERT_GE(f.n, 1);
  // The edge is rounded by the margin about the core corner (R + m, 0, -m), which lies
  // m (cos t + sin t) further out along the side's normal than the sharp corner.
  EXPECT_NEAR(f.c[0].distance, -(depth + kM - kM * (std::cos(tilt) + std::sin(tilt))), 2e-6);
  EXPECT_GT(f.c[0].normal.dot(-radial), std::cos(1 * M_PI / 180));
  EXPECT_NEAR(std::hypot(f.c[0].on_plate.x(), f.c[0].on_plate.y()), kR, 2e-4);
}

TEST(HoleContact, FaceOverTheHoleAndOutsideTheSquareFindNothing) {
  const HolePlateShape plate(kR, kA, kT, kM);
  // The body's face 0.1 mm above the top face, centred: it spans less than the hole, so
  // its rounded rim is only near the rounded edge: speculative contacts at the distance
  // between the two tubes' centres less both margins.
  const Found over = contacts(plate, cylinder_at(btVector3(0, 0, kh + 1e-4)));
  EXPECT_GT(over.n, 0);
  const double expected = std::hypot((kR + kM) - (kr - kM), 1e-4 + 2 * kM) - 2 * kM;
  for (int i = 0; i < over.n; ++i) EXPECT_NEAR(over.c[i].distance, expected, 1e-9);
  // Aligned in the bore, in the clearance: the speculative side contacts are 0.15 mm away.
  const Found in_bore = contacts(plate, cylinder_at(btVector3(0, 0, 0)));
  for (int i = 0; i < in_bore.n; ++i) EXPECT_NEAR(in_bore.c[i].distance, kR - kr, 1e-9);
  // Beyond the square the plate boxes carry the contact, not this shape.
  EXPECT_EQ(contacts(plate, cylinder_at(btVector3(kA + kr + 1e-3, 0, kh - 1e-5))).n, 0);
}

TEST(HoleContact, RimLowestPointIsRefinedBetweenSamples) {
  const HolePlateShape plate(kR, kA, kT, kM);
  // Tilt about an axis between the fixed samples: the lowest rim point sits between them;
  // its refined depth must match the closed form within a micrometre.
  const double tilt = 10 * M_PI / 180, yaw = 0.3;
  btTransform X;
  X.setIdentity();
  X.setBasis(btMatrix3x3(
      btQuaternion(btVector3(std::cos(yaw), std::sin(yaw), 0).cross(btVector3(0, 0, 1)).normalized(), tilt)));
  // Put the lowest point of the core rim (radius r - m) over the plate at height 0.05 mm.
  const btVector3 u = X.getBasis().getColumn(2);
  const btVector3 down = (btVector3(0, 0, -1) - btVector3(0, 0, -1).dot(u) * u).normalized();
  const btVector3 low_target(0.015 * std::cos(yaw + M_PI), 0.015 * std::sin(yaw + M_PI), 5e-5 + kM);
  X.setOrigin(low_target - (kr - kM) * down + (kh - kM) * u);
  const Found f = contacts(plate, X);
  ASSERT_GE(f.n, 1);
  EXPECT_NEAR(f.c[0].distance, 5e-5, 1e-6);
  EXPECT_NEAR(f.c[0].normal.z(), 1.0, 1e-9);
}

// Bullet's manifold merges a new point into any within its breaking threshold, so the
// contacts handed to it must be at least that far apart on both bodies, and a merge must
// keep the deepest: over random tilted poses about the hole's edge (seeded), every contact
// found without merging lies within the radius of a merged one at least as deep, and the
// deepest contact survives.
TEST(HoleContact, ContactsCloserThanTheMergeRadiusAreOneTheDeepest) {
  const HolePlateShape plate(kR, kA, kT, kM);
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int merged_groups = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double tilt = 0.7 * unit(rng), yaw = 2 * M_PI * unit(rng), along = 2 * M_PI * unit(rng);
    btTransform X;
    X.setIdentity();
    X.setBasis(btMatrix3x3(btQuaternion(btVector3(std::cos(yaw), std::sin(yaw), 0), tilt)));
    const btVector3 u = X.getBasis().getColumn(2);
    // The tip's centre near the edge circle, up to 0.6 mm below or above the top face.
    const btVector3 tip(kR * 0.3 * std::cos(along), kR * 0.3 * std::sin(along), -6e-4 + 1.2e-3 * unit(rng));
    X.setOrigin(tip + kh * u);
    Found all, merged;
    all.n = cylinder_plate_contacts(plate, X, kr, kh, kM, kThreshold, 0.0, all.c, 8);
    merged.n = cylinder_plate_contacts(plate, X, kr, kh, kM, kThreshold, kMergeRadius, merged.c, 8);
    if (all.n == 0) continue;
    ASSERT_GE(merged.n, 1);
    EXPECT_EQ(merged.c[0].distance, all.c[0].distance) << "trial " << trial << ": the deepest contact was lost";
    const auto on_cyl = [](const PlateContact& c) { return c.on_plate + c.normal * c.distance; };
    for (int i = 0; i < merged.n; ++i)
      for (int j = i + 1; j < merged.n; ++j) {
        EXPECT_GE((merged.c[i].on_plate - merged.c[j].on_plate).length(), kMergeRadius) << "trial " << trial;
        EXPECT_GE((on_cyl(merged.c[i]) - on_cyl(merged.c[j])).length(), kMergeRadius) << "trial " << trial;
      }
    for (int i = 0; i < all.n; ++i) {
      bool covered = false;
      for (int j = 0; j < merged.n && !covered; ++j)
        covered = merged.c[j].distance <= all.c[i].distance &&
                  ((merged.c[j].on_plate - all.c[i].on_plate).length() < kMergeRadius ||
                   (on_cyl(merged.c[j]) - on_cyl(all.c[i])).length() < kMergeRadius);
      // A contact beyond the capacity of 8 may be neither kept nor covered; all found fit here.
      if (all.n < 8) {
        EXPECT_TRUE(covered) << "trial " << trial << ": contact " << i << " dropped, not merged";
      }
    }
    if (merged.n < all.n) ++merged_groups;
  }
  EXPECT_GT(merged_groups, 10) << "the poses never produced nearby candidates: the test shows nothing";
}

// The manifold holds the contacts of the current step only. A cylinder pressed 20 µm into
// the top face, then lifted to 0.3 mm above it (past the processing threshold, within the
// breaking threshold): Bullet would keep the old points, carried by the bodies along their
// old normals, and once such a point read as touching 0.1 mm from the true surfaces (draw
// 3028, `docs/task_files.md#scene-files`); the algorithm removes every point no current contact stands
// for. Back in contact, the points come back.
TEST(HoleContact, TheManifoldKeepsOnlyTheCurrentContacts) {
  HoleContactAlgorithms algorithms;
  btDefaultCollisionConstructionInfo info;
  info.m_customCollisionAlgorithmMaxElementSize = HoleContactAlgorithms::max_algorithm_size();
  btDefaultCollisionConfiguration config(info);
  btCollisionDispatcher dispatcher(&config);
  algorithms.register_with(dispatcher);
  btDbvtBroadphase broadphase;
  btCollisionWorld world(&dispatcher, &broadphase, &config);

  HolePlateShape plate(kR, kA, kT, kM);
  btCylinderShapeZ cylinder(btVector3(0.015, 0.015, kh));  // a face wider than the hole (the head)
  cylinder.setMargin(kM);
  btCollisionObject plate_object, cylinder_object;
  plate_object.setCollisionShape(&plate);
  cylinder_object.setCollisionShape(&cylinder);
  for (btCollisionObject* o : {&plate_object, &cylinder_object}) {
    o->setContactProcessingThreshold(1e-4);
    world.addCollisionObject(o);
  }
  // The breaking threshold the scene sets (the compound's; here the shapes' own 2 % of size
  // would do too): 0.5 mm.
  const auto points = [&]() {
    world.performDiscreteCollisionDetection();
    int n = 0;
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
      btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
      m->setContactBreakingThreshold(kMergeRadius);
      n += m->getNumContacts();
    }
    return n;
  };
  cylinder_object.setWorldTransform(cylinder_at(btVector3(0, 0, kh - 2e-5)));
  EXPECT_EQ(points(), 4);  // the face on its four fixed rim points
  cylinder_object.setWorldTransform(cylinder_at(btVector3(0, 0, kh + 3e-4)));
  EXPECT_EQ(points(), 0) << "points left behind by the surfaces";
  EXPECT_EQ(dispatcher.getNumManifolds(), 1) << "the pair itself must stay (its AABBs still overlap)";
  cylinder_object.setWorldTransform(cylinder_at(btVector3(0, 0, kh - 2e-5)));
  EXPECT_EQ(points(), 4);
  for (btCollisionObject* o : {&plate_object, &cylinder_object}) world.removeCollisionObject(o);
}

// The batch distances, computed one way: by SSE2, by AVX or as hole_contact.cpp calls them.
enum class BatchWay { kSse2, kAvx, kChosen };

void batch_rim(BatchWay way, const HolePlateShape& p, const Cylinder& cy, double k, double (&D)[kRimSamples]) {
  switch (way) {
    case BatchWay::kSse2: return rim_distances_sse2<kRimSamples>(p, cy, k, p.rim_cos(), p.rim_sin(), D);
#ifdef QUATASC_HOLE_AVX
    case BatchWay::kAvx: return rim_distances_avx<kRimSamples>(p, cy, k, p.rim_cos(), p.rim_sin(), D);
#else
    case BatchWay::kAvx: break;
#endif
    case BatchWay::kChosen: return rim_distances<kRimSamples>(p, cy, k, p.rim_cos(), p.rim_sin(), D);
  }
}

void batch_edge(BatchWay way, const HolePlateShape& p, const Cylinder& cy, double z_e, const bool (&covers)[2],
                double (&D)[kEdgeSamples]) {
  switch (way) {
    case BatchWay::kSse2: return edge_distances_sse2<kEdgeSamples>(p, cy, z_e, covers, p.edge_cos(), p.edge_sin(), D);
#ifdef QUATASC_HOLE_AVX
    case BatchWay::kAvx: return edge_distances_avx<kEdgeSamples>(p, cy, z_e, covers, p.edge_cos(), p.edge_sin(), D);
#else
    case BatchWay::kAvx: break;
#endif
    case BatchWay::kChosen: return edge_distances<kEdgeSamples>(p, cy, z_e, covers, p.edge_cos(), p.edge_sin(), D);
  }
}

class HoleBatchDistances : public ::testing::TestWithParam<BatchWay> {};

// The batch distances (several samples at a time) are the scalar ones to the last bit, on
// cylinders drawn around the hole: in the bore, on the top face, tilted across the edge,
// beyond the plate's square, with either end face covering the hole or neither, and a few
// with a NaN in their pose.

TEST_P(HoleBatchDistances, AreTheScalarOnesBitForBit) {
  if (GetParam() == BatchWay::kAvx) {
#ifdef QUATASC_HOLE_AVX
    if (!cpu_has_avx()) GTEST_SKIP() << "this processor has no AVX";
#else
    GTEST_SKIP() << "AVX batch distances not built (not GCC or Clang on x86-64)";
#endif
  }
  const HolePlateShape plate(kR, kA, kT, kM);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(-0.025, 0.025), z(-0.02, 0.02), tilt(-1.2, 1.2), spin(-3.2, 3.2),
      radius(0.008, 0.02), half(0.002, 0.012);
  // The same bits, or both NaN (a NaN's payload may come from either operand of a sum).
  const auto same = [](double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
  };
  int rim_finite = 0, edge_finite = 0, edge_covered = 0, nan = 0;
  for (int k = 0; k < 4000; ++k) {
    btTransform X;
    X.setOrigin(btVector3(k % 4 == 0 ? 0.1 * xy(rng) : xy(rng), xy(rng), z(rng)));
    if (k % 101 == 7) X.getOrigin()[k % 3] = std::numeric_limits<double>::quiet_NaN();  // a pose gone bad
    X.setBasis(btMatrix3x3(btQuaternion(spin(rng), tilt(rng), spin(rng))));
    const double r = radius(rng), h = half(rng), m = kM;
    const btMatrix3x3& B = X.getBasis();
    const Cylinder cy{X.getOrigin(), B.getColumn(2), B.getColumn(0), B.getColumn(1), r - m, h - m, m};
    for (double side : {-1.0, 1.0}) {
      double D[kRimSamples];
      batch_rim(GetParam(), plate, cy, side, D);
      for (int i = 0; i < kRimSamples; ++i) {
        const double scalar = rim_distance(plate, cy, side, plate.rim_cos()[i], plate.rim_sin()[i]);
        ASSERT_TRUE(same(D[i], scalar)) << "rim, case " << k << " sample " << i << ": " << D[i] << " vs " << scalar;
        rim_finite += std::isfinite(scalar);
        nan += std::isnan(scalar);
      }
    }
    const bool covers_cases[3][2] = {{false, false}, {true, false}, {false, true}};
    for (const auto& covers : covers_cases)
      for (double z_e : {-plate.margin(), -plate.thickness() + plate.margin()}) {
        double D[kEdgeSamples];
        batch_edge(GetParam(), plate, cy, z_e, covers, D);
        for (int i = 0; i < kEdgeSamples; ++i) {
          const double scalar = edge_distance(plate, cy, z_e, covers, plate.edge_cos()[i], plate.edge_sin()[i]);
          ASSERT_TRUE(same(D[i], scalar)) << "edge, case " << k << " sample " << i << ": " << D[i] << " vs " << scalar;
          edge_finite += std::isfinite(scalar);
          nan += std::isnan(scalar);
          edge_covered += (covers[0] || covers[1]) && !std::isfinite(scalar);
        }
      }
  }
  // Every branch was taken: rims over the square and beyond it, edge samples left out.
  EXPECT_GT(rim_finite, 50000);
  EXPECT_LT(rim_finite, 4000 * 2 * kRimSamples);
  EXPECT_GT(edge_finite, 100000);
  EXPECT_GT(edge_covered, 1000);
  EXPECT_GT(nan, 1000);  // the bad poses' samples: NaN, not a contact, by every way
}

// The scans' local minima, against the test written out: drawn circles with ties (values
// from a small set), +inf samples and samples at the threshold, around the wrap.
template <int N>
void expect_local_minima_as_written(std::mt19937_64& rng) {
  const double levels[] = {0.001, 0.002, 0.003, 0.004, std::numeric_limits<double>::infinity()};
  std::uniform_int_distribution<int> level(0, 4);
  const double threshold = 0.003;
  for (int k = 0; k < 2000; ++k) {
    double D[N];
    for (double& d : D) d = levels[level(rng)];
    std::uint64_t expected = 0;
    for (int i = 0; i < N; ++i) {
      const double prev = D[(i + N - 1) % N], next = D[(i + 1) % N];
      if (D[i] < threshold && D[i] < prev && D[i] <= next) expected |= std::uint64_t{1} << i;
    }
    ASSERT_EQ(local_minima<N>(D, threshold), expected) << N << " samples, circle " << k;
  }
}

TEST(HoleContact, LocalMinimaAreTheScansTestAsWritten) {
  std::mt19937_64 rng(11);
  expect_local_minima_as_written<kRimSamples>(rng);
  expect_local_minima_as_written<kEdgeSamples>(rng);
  // A single minimum at either end of the circle, where the test wraps around.
  double D[kRimSamples];
  std::fill(D, D + kRimSamples, 0.002);
  D[0] = 0.001;
  EXPECT_EQ(local_minima<kRimSamples>(D, 0.003), std::uint64_t{1});
  D[0] = 0.002;
  D[kRimSamples - 1] = 0.001;
  EXPECT_EQ(local_minima<kRimSamples>(D, 0.003), std::uint64_t{1} << (kRimSamples - 1));
  EXPECT_EQ(local_minima<kRimSamples>(D, 0.001), std::uint64_t{0});  // not below the threshold
}

INSTANTIATE_TEST_SUITE_P(EveryWay, HoleBatchDistances,
                         ::testing::Values(BatchWay::kSse2, BatchWay::kAvx, BatchWay::kChosen),
                         [](const ::testing::TestParamInfo<BatchWay>& info) {
                           switch (info.param) {
                             case BatchWay::kSse2: return std::string("Sse2");
                             case BatchWay::kAvx: return std::string("Avx");
                             case BatchWay::kChosen: return std::string("Chosen");
                           }
                           return std::string("Unknown");
                         });

}  // namespace
}  // namespace quatasc::sim::detail
