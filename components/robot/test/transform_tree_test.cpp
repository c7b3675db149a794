#include "mavi/robot/transform_tree.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace mavi::robot {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

// As a TFMessage looks to add_transforms() (the accessors fastddsgen generates), without DDS.
struct Vec {
  double x_ = 0, y_ = 0, z_ = 0;
  double x() const { return x_; }
  double y() const { return y_; }
  double z() const { return z_; }
};
struct Rot {
  double w_ = 1, x_ = 0, y_ = 0, z_ = 0;
  double w() const { return w_; }
  double x() const { return x_; }
  double y() const { return y_; }
  double z() const { return z_; }
};
struct Transform {
  Vec translation_;
  Rot rotation_;
  const Vec& translation() const { return translation_; }
  const Rot& rotation() const { return rotation_; }
};
struct Header {
  std::string frame_id_;
  const std::string& frame_id() const { return frame_id_; }
};
struct Stamped {
  Header header_;
  std::string child_frame_id_;
  Transform transform_;
  const Header& header() const { return header_; }
  const std::string& child_frame_id() const { return child_frame_id_; }
  const Transform& transform() const { return transform_; }
};
struct Message {
  std::vector<Stamped> transforms_;
  const std::vector<Stamped>& transforms() const { return transforms_; }
};

TEST(TransformTree, ComposesThroughIntermediateFramesBothWays) {
  TransformTree tree;
  EXPECT_EQ(tree.set("base_link", "mast", pose(0.1, 0, 0.5, M_PI / 2)),
            TransformTree::SetResult::kAdded);
  tree.set("mast", "laser", pose(0.2, 0, 0, 0));
  tree.set("base_link", "imu", pose(0, 0, 0.1, 0));
  const auto laser = tree.lookup("base_link", "laser");
  ASSERT_TRUE(laser);
  // 0.2 along the mast's x, which is base_link's y.
  EXPECT_TRUE(laser->translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.5), 1e-12));
  EXPECT_NEAR(std::atan2(laser->linear()(1, 0), laser->linear()(0, 0)), M_PI / 2, 1e-12);
  // Between two branches: the laser seen from the IMU.
  const auto from_imu = tree.lookup("imu", "laser");
  ASSERT_TRUE(from_imu);
  EXPECT_TRUE(from_imu->translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.4), 1e-12));
  const auto back = tree.lookup("laser", "base_link");
  ASSERT_TRUE(back);
  EXPECT_TRUE((*back * *laser).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  EXPECT_TRUE(tree.lookup("base_link", "base_link"));
  EXPECT_EQ(tree.parent_of("laser"), "mast");
  EXPECT_FALSE(tree.parent_of("base_link"));
  EXPECT_TRUE(tree.has_frame("base_link"));
}

TEST(TransformTree, UnknownAndUnconnectedFramesDoNotResolve) {
  TransformTree tree;
  tree.set("base_link", "laser", pose(0.15, 0, 0.3, 0));
  tree.set("map", "odom", pose(1, 2, 0, 0));
  EXPECT_FALSE(tree.lookup("base_link", "camera"));
  EXPECT_FALSE(tree.lookup("base_link", "odom")) << "two trees until odom -> base_link comes";
  tree.set("odom", "base_link", pose(0.5, 0, 0, 0));
  const auto laser_in_map = tree.lookup("map", "laser");
  ASSERT_TRUE(laser_in_map);
  EXPECT_TRUE(laser_in_map->translation().isApprox(Eigen::Vector3d(1.65, 2, 0.3), 1e-12));
}

TEST(TransformTree, UpdatesReparentingAndBadLinksAreTold) {
  TransformTree tree;
  tree.set("base_link", "laser", pose(0.15, 0, 0.3, 0));
  EXPECT_EQ(tree.set("base_link", "laser", pose(0.2, 0, 0.3, 0)),
            TransformTree::SetResult::kUpdated);
  EXPECT_NEAR(tree.lookup("base_link", "laser")->translation().x(), 0.2, 1e-12);
  EXPECT_EQ(tree.set("mast", "laser", pose(0, 0, 0, 0)), TransformTree::SetResult::kReparented);
  // A loop, a frame its own parent, empty names, NaN: refused, the tree unchanged.
  tree.set("base_link", "mast", pose(0, 0, 1, 0));
  EXPECT_EQ(tree.set("laser", "base_link", pose(0, 0, 0, 0)), TransformTree::SetResult::kRejected);
  EXPECT_EQ(tree.set("laser", "laser", pose(0, 0, 0, 0)), TransformTree::SetResult::kRejected);
  EXPECT_EQ(tree.set("", "x", pose(0, 0, 0, 0)), TransformTree::SetResult::kRejected);
  EXPECT_EQ(tree.set("base_link", "x", pose(std::nan(""), 0, 0, 0)),
            TransformTree::SetResult::kRejected);
  EXPECT_FALSE(tree.has_frame("x"));
  EXPECT_TRUE(tree.lookup("base_link", "laser"));
  EXPECT_FALSE(tree.parent_of("base_link"));
}

TEST(TransformTree, TakesATfMessageAndRejectsFarFromUnitQuaternions) {
  Message m;
  Stamped a;
  a.header_.frame_id_ = "base_link";
  a.child_frame_id_ = "laser";
  a.transform_.translation_ = {0.15, 0, 0.3};
  a.transform_.rotation_ = {std::cos(0.25), 0, 0, std::sin(0.25) * 1.01};  // near unit: normalized
  Stamped b = a;
  b.child_frame_id_ = "camera";
  b.transform_.rotation_ = {0, 0, 0, 0};
  Stamped c = a;
  c.child_frame_id_ = "sonar";
  c.transform_.rotation_ = {std::numeric_limits<double>::quiet_NaN(), 0, 0, 1};
  m.transforms_ = {a, b, c};
  TransformTree tree;
  EXPECT_EQ(add_transforms(tree, m), 2u);
  const auto laser = tree.lookup("base_link", "laser");
  ASSERT_TRUE(laser);
  EXPECT_NEAR(Eigen::Quaterniond(laser->linear()).norm(), 1.0, 1e-12);
  EXPECT_NEAR(laser->translation().z(), 0.3, 1e-12);
  EXPECT_FALSE(tree.has_frame("camera"));
  EXPECT_FALSE(tree.has_frame("sonar"));
}

}  // namespace
}  // namespace mavi::robot
