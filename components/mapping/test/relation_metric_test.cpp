#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mavi/mapping/carmen_log.hpp"
#include "mavi/mapping/relation_metric.hpp"

namespace mavi::mapping {
namespace {

constexpr double kDeg = 180 / M_PI;

TEST(RelationMetric, AnIdentityTrajectoryAgainstZeroMotionsHasNoError) {
  const std::vector<StampedPose> trajectory{{0, {}}, {1, {}}, {2, {}}};
  const std::vector<Relation> relations{{0, 1, {}}, {1, 2, {}}, {0, 2, {}}};
  const auto e = relation_error(trajectory, relations);
  EXPECT_EQ(e.used, 3u);
  EXPECT_EQ(e.unmatched, 0u);
  EXPECT_DOUBLE_EQ(e.trans_mean_m, 0);
  EXPECT_DOUBLE_EQ(e.trans_std_m, 0);
  EXPECT_DOUBLE_EQ(e.rot_mean_deg, 0);
  EXPECT_DOUBLE_EQ(e.rot_std_deg, 0);
}

TEST(RelationMetric, ATrajectoryThatAgreesWithItsRelationsHasNoError) {
  const std::vector<StampedPose> trajectory{
      {0, {1, 2, 0.3}}, {1, {4, -1, 2.9}}, {2, {-3, 0.5, -2.0}}};
  std::vector<Relation> relations;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      relations.push_back({double(i), double(j), between(trajectory[i].pose, trajectory[j].pose)});
  const auto e = relation_error(trajectory, relations);
  EXPECT_EQ(e.used, 9u);
  EXPECT_NEAR(e.trans_mean_m, 0, 1e-12);
  EXPECT_NEAR(e.rot_mean_deg, 0, 1e-12);
}

TEST(RelationMetric, AKnownTranslationError) {
  // δ = (1, 0, 0), δ* = (1.3, 0.4, 0): e = δ*⁻¹ ⊕ δ = (1 − 1.3, 0 − 0.4, 0) = (−0.3, −0.4, 0),
  // |e_t| = 0.5 m, |e_θ| = 0.
  const std::vector<StampedPose> trajectory{{0, {0, 0, 0}}, {1, {1, 0, 0}}};
  const auto e = relation_error(trajectory, {{0, 1, {1.3, 0.4, 0}}});
  EXPECT_EQ(e.used, 1u);
  EXPECT_NEAR(e.trans_mean_m, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(e.trans_std_m, 0);  // one relation: no spread
  EXPECT_NEAR(e.rot_mean_deg, 0, 1e-12);
}

TEST(RelationMetric, AKnownRotationAndTranslationError) {
  // x_i = (3, −1, π), x_j = x_i ⊕ (1.3, 2.4, π/2 + 0.3) = (3 − 1.3, −1 − 2.4, 3π/2 + 0.3)
  //     = (1.7, −3.4, −π/2 + 0.3), so δ = x_i⁻¹ ⊕ x_j = (1.3, 2.4, π/2 + 0.3).
  // δ* = (1, 2, π/2): e = δ*⁻¹ ⊕ δ has translation R(−π/2)·((1.3, 2.4) − (1, 2)) =
  // R(−π/2)·(0.3, 0.4) = (0.4, −0.3), |e_t| = 0.5 m, and rotation 0.3 rad = 17.188733853924695°.
  const std::vector<StampedPose> trajectory{{10, {3, -1, M_PI}},
                                            {11, {1.7, -3.4, -M_PI / 2 + 0.3}}};
  const auto e = relation_error(trajectory, {{10, 11, {1, 2, M_PI / 2}}});
  EXPECT_NEAR(e.trans_mean_m, 0.5, 1e-12);
  EXPECT_NEAR(e.rot_mean_deg, 0.3 * kDeg, 1e-10);
}

TEST(RelationMetric, TheRotationErrorIsWrapped) {
  // δ*θ = 3.0, δθ = −3.0: e_θ = −6.0 rad ≡ 2π − 6 = 0.28318530717958623 rad, not 6 rad.
  const std::vector<StampedPose> trajectory{{0, {}}, {1, {0, 0, -3.0}}};
  const auto e = relation_error(trajectory, {{0, 1, {0, 0, 3.0}}});
  EXPECT_NEAR(e.rot_mean_deg, (2 * M_PI - 6.0) * kDeg, 1e-10);
}

TEST(RelationMetric, MeanAndSampleStandardDeviation) {
  // |e_t| = 0.5 and 0: mean 0.25, sample std sqrt(2 · 0.25² / (2 − 1)) = 0.35355339059327373.
  const std::vector<StampedPose> trajectory{{0, {0, 0, 0}}, {1, {1, 0, 0}}};
  const auto e = relation_error(trajectory, {{0, 1, {1.3, 0.4, 0}}, {0, 1, {1, 0, 0}}});
  EXPECT_EQ(e.used, 2u);
  EXPECT_NEAR(e.trans_mean_m, 0.25, 1e-12);
  EXPECT_NEAR(e.trans_std_m, std::sqrt(2 * 0.25 * 0.25), 1e-12);
}

TEST(RelationMetric, UnmatchedRelationsAreCountedNotUsed) {
  const std::vector<StampedPose> trajectory{{0, {0, 0, 0}}, {1, {1, 0, 0}}};
  const auto e = relation_error(trajectory, {{0, 1, {1.3, 0.4, 0}}, {0, 5, {}}, {-3, 1, {}}});
  EXPECT_EQ(e.used, 1u);
  EXPECT_EQ(e.unmatched, 2u);
  EXPECT_NEAR(e.trans_mean_m, 0.5, 1e-12);
}

TEST(RelationMetric, NoRelationUsedGivesNaN) {
  const auto e = relation_error({{0, {}}}, {{3, 4, {}}});
  EXPECT_EQ(e.used, 0u);
  EXPECT_EQ(e.unmatched, 1u);
  EXPECT_TRUE(std::isnan(e.trans_mean_m));
  EXPECT_TRUE(std::isnan(e.rot_std_deg));
}

TEST(RelationMetric, TheToleranceIsRespected) {
  const std::vector<StampedPose> trajectory{{0, {0, 0, 0}}, {1.0005, {1, 0, 0}}};
  const std::vector<Relation> relations{{0, 1, {1.3, 0.4, 0}}};
  EXPECT_EQ(relation_error(trajectory, relations, 1e-3).used, 1u);
  EXPECT_EQ(relation_error(trajectory, relations, 1e-4).unmatched, 1u);
  // A relation stamp after the last trajectory stamp, within the tolerance.
  EXPECT_EQ(relation_error(trajectory, {{0, 1.0009, {}}}, 1e-3).used, 1u);
  EXPECT_EQ(relation_error(trajectory, {{0, 1.0016, {}}}, 1e-3).unmatched, 1u);
  EXPECT_THROW(relation_error(trajectory, relations, -1), std::runtime_error);
  EXPECT_THROW(relation_error(trajectory, relations, std::nan("")), std::runtime_error);
}

TEST(RelationMetric, TheNearestStampWinsNotTheFirstWithinTolerance) {
  // Intel logs scans about 1 ms apart: the relation's stamp must pick its own scan.
  const std::vector<StampedPose> trajectory{
      {0, {}}, {1.0, {5, 0, 0}}, {1.0008, {1, 0, 0}}, {0.9993, {7, 0, 0}}};
  const auto e = relation_error(trajectory, {{0, 1.0007, {1, 0, 0}}}, 1e-3);
  EXPECT_EQ(e.used, 1u);
  EXPECT_NEAR(e.trans_mean_m, 0, 1e-12);
  const auto before = relation_error(trajectory, {{0, 0.9994, {7, 0, 0}}}, 1e-3);
  EXPECT_NEAR(before.trans_mean_m, 0, 1e-12);
}

TEST(RelationMetric, AnUnsortedTrajectoryScoresAsASortedOne) {
  const std::vector<StampedPose> sorted{
      {1, {0, 0, 0}}, {2, {1, 0, 0.1}}, {3, {2, 0.5, 0.3}}, {4, {2.5, 1.5, 1.0}}};
  const std::vector<StampedPose> shuffled{sorted[2], sorted[0], sorted[3], sorted[1]};
  const std::vector<Relation> relations{
      {1, 2, {1.1, 0, 0.1}}, {2, 3, {1, 0.3, 0.25}}, {3, 4, {1, 1, 0.6}}, {1, 4, {2.5, 1.4, 1.1}}};
  const auto a = relation_error(sorted, relations), b = relation_error(shuffled, relations);
  EXPECT_EQ(b.used, 4u);
  EXPECT_GT(a.trans_mean_m, 0.01);
  EXPECT_DOUBLE_EQ(a.trans_mean_m, b.trans_mean_m);
  EXPECT_DOUBLE_EQ(a.trans_std_m, b.trans_std_m);
  EXPECT_DOUBLE_EQ(a.rot_mean_deg, b.rot_mean_deg);
  EXPECT_DOUBLE_EQ(a.rot_std_deg, b.rot_std_deg);
}

TEST(RelationMetric, AmongEqualStampsTheFirstInTheTrajectoryIsTaken) {
  const std::vector<StampedPose> trajectory{{0, {}}, {1, {1, 0, 0}}, {1, {9, 0, 0}}};
  EXPECT_NEAR(relation_error(trajectory, {{0, 1, {1, 0, 0}}}).trans_mean_m, 0, 1e-12);
  // From below, too: the stamp before the relation's is found at the end of its run.
  EXPECT_NEAR(relation_error(trajectory, {{0, 1.0002, {1, 0, 0}}}).trans_mean_m, 0, 1e-12);
}

TEST(RelationMetric, ANonFiniteTrajectoryIsAnError) {
  EXPECT_THROW(relation_error({{std::nan(""), {}}}, {}), std::runtime_error);
  EXPECT_THROW(relation_error({{0, {0, std::nan(""), 0}}}, {}), std::runtime_error);
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(RelationMetric, ReadsRelations) {
  const auto path = write_file(
      "ok.relations",
      "# t1 t2 x y z roll pitch yaw\n"
      "976052905.167303 976052911.885496 -0.056990 -0.128430 0.000000 0.000000 0.000000 -1.682210\n"
      "\n"
      "1134864645.90321 1134864646.32420 0.31293 0.02935 0.00000  0.00000 0.00000 0.24198\r\n");
  const auto relations = read_relations(path);
  ASSERT_EQ(relations.size(), 2u);
  EXPECT_DOUBLE_EQ(relations[0].t1, 976052905.167303);
  EXPECT_DOUBLE_EQ(relations[0].t2, 976052911.885496);
  EXPECT_DOUBLE_EQ(relations[0].delta.x, -0.056990);
  EXPECT_DOUBLE_EQ(relations[0].delta.y, -0.128430);
  EXPECT_DOUBLE_EQ(relations[0].delta.yaw, -1.682210);
  EXPECT_DOUBLE_EQ(relations[1].t1, 1134864645.90321);
  EXPECT_DOUBLE_EQ(relations[1].delta.yaw, 0.24198);
}

TEST(RelationMetric, MalformedRelationsThrowWithTheirLineNumber) {
  const std::string good = "1 2 0 0 0 0 0 0\n";
  for (const std::string bad :
       {"1 2 0 0 0 0 0", "1 2 0 0 0 0 0 0 9", "1 2 x 0 0 0 0 0", "1 2 0 0 0.5 0 0 0",
        "1 2 0 0 0 0.1 0 0", "nan 2 0 0 0 0 0 0", "1 2 0 inf 0 0 0 0"}) {
    const auto path = write_file("bad.relations", good + "# comment\n" + bad + "\n" + good);
    try {
      read_relations(path);
      ADD_FAILURE() << "no error for: " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ":3: ", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(read_relations("/nonexistent/x.relations"), std::runtime_error);
}

#ifdef MAVI_DATA_DIR
// The README's "Raw odometry" row: the FLASER odometry poses scored as they are.
void expect_raw_odometry(const std::string& log_name, double trans_mean, double trans_std,
                         double rot_mean, double rot_std, double rot_tolerance) {
  const std::string base = std::string(MAVI_DATA_DIR "/slam/") + log_name;
  const auto log = read_carmen_log(base + ".clf");
  const auto relations = read_relations(base + ".relations");
  std::vector<StampedPose> trajectory;
  for (const LaserReading& r : log.scans) trajectory.push_back({r.stamp, r.odom});
  const auto e = relation_error(trajectory, relations);
  EXPECT_EQ(e.unmatched, 0u) << log_name;  // every relation stamp is a laser stamp
  EXPECT_EQ(e.used, relations.size());
  // The published figures to their printed precision: a little over half a unit of the last
  // digit, for the step rounding that takes CSAIL's 5.29447 m and 8.24457° to 5.30 and 8.25.
  EXPECT_NEAR(e.trans_mean_m, trans_mean, 0.006) << log_name;
  EXPECT_NEAR(e.trans_std_m, trans_std, 0.006) << log_name;
  EXPECT_NEAR(e.rot_mean_deg, rot_mean, rot_tolerance) << log_name;
  EXPECT_NEAR(e.rot_std_deg, rot_std, rot_tolerance) << log_name;
}

TEST(RelationMetric, RawOdometryOfIntel) {
  expect_raw_odometry("intel", 7.37, 14.35, 39.2, 53.8, 0.06);
}

TEST(RelationMetric, RawOdometryOfCsail) {
  expect_raw_odometry("mit-csail", 1.68, 5.30, 5.07, 8.25, 0.006);
}
#endif

}  // namespace
}  // namespace mavi::mapping
