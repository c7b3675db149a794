// Runtime::observe_publications and the frame ids read from a message's shape (frame_ids.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>

#include "mavi/runtime/runtime.hpp"
#include "nav_msgs/msg/Odometry.hpp"
#include "nav_msgs/msg/Path.hpp"
#include "sensor_msgs/msg/LaserScan.hpp"
#include "std_msgs/msg/String.hpp"
#include "tf2_msgs/msg/TFMessage.hpp"

namespace mavi {
namespace {

using Ids = std::vector<std::string>;

TEST(FrameIds, AreReadFromHeadersChildFramesTransformsAndPoses) {
  Ids ids;
  sensor_msgs::msg::LaserScan scan;
  scan.header().frame_id("laser");
  collect_frame_ids(scan, ids);
  EXPECT_EQ(ids, Ids{"laser"});

  ids.clear();
  nav_msgs::msg::Odometry odom;
  odom.header().frame_id("odom");
  odom.child_frame_id("base_link");
  collect_frame_ids(odom, ids);
  EXPECT_EQ(ids, (Ids{"odom", "base_link"}));

  ids.clear();
  tf2_msgs::msg::TFMessage tf;
  for (const char* child : {"a", "b"}) {
    geometry_msgs::msg::TransformStamped t;
    t.header().frame_id("base_link");
    t.child_frame_id(child);
    tf.transforms().push_back(t);
  }
  collect_frame_ids(tf, ids);
  EXPECT_EQ(ids, (Ids{"base_link", "a", "base_link", "b"}));

  ids.clear();
  nav_msgs::msg::Path path;
  path.header().frame_id("map");
  path.poses().resize(2);
  path.poses()[1].header().frame_id("odom");
  collect_frame_ids(path, ids);
  EXPECT_EQ(ids, (Ids{"map", "", "odom"})) << "an empty id is reported: the caller judges it";

  ids.clear();
  collect_frame_ids(std_msgs::msg::String(), ids);
  EXPECT_TRUE(ids.empty());
}

// collect_frame_ids() reads the header, child_frame_id, and the elements of `transforms` and
// `poses`: that is every frame id of every message in idl/ as long as no other field holds a
// stamped message or names a frame. This keeps it so: a new message that nests a stamped one
// under another name, or adds a frame field, fails here until frame_ids.hpp reads it.
TEST(FrameIds, EveryFieldOfTheIdlThatNamesAFrameIsOneThatIsRead) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(MAVI_SOURCE_DIR) / "idl";
  std::map<std::string, std::string> text;  // "pkg::msg::Name" -> its IDL
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".idl") continue;
    std::ifstream in(entry.path());
    std::stringstream body;
    body << in.rdbuf();
    const fs::path rel = fs::relative(entry.path(), root);  // pkg/msg/Name.idl
    text[rel.begin()->string() + "::msg::" + entry.path().stem().string()] = body.str();
  }
  ASSERT_GT(text.size(), 30u);
  const std::regex member(R"(^\s*(sequence<)?\s*([A-Za-z_][\w:]*)\s*>?\s+(\w+)\s*(\[\d+\])?\s*;)");
  // A type is stamped when it has a header, or a member of a stamped type (transitively).
  std::map<std::string, bool> stamped;
  std::function<bool(const std::string&)> is_stamped = [&](const std::string& type) {
    if (type == "std_msgs::msg::Header") return true;
    if (const auto it = stamped.find(type); it != stamped.end()) return it->second;
    stamped[type] = false;  // a cycle guard; IDL structs do not nest themselves
    bool result = false;
    if (const auto it = text.find(type); it != text.end()) {
      std::istringstream lines(it->second);
      for (std::string line; std::getline(lines, line);) {
        std::smatch m;
        if (std::regex_search(line, m, member) && is_stamped(m[2].str())) result = true;
      }
    }
    return stamped[type] = result;
  };
  std::vector<std::string> unread;
  for (const auto& [type, idl] : text) {
    std::istringstream lines(idl);
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, member)) continue;
      const std::string field = m[3].str(), field_type = m[2].str();
      const bool sequence = m[1].matched;
      const bool read = (field_type == "std_msgs::msg::Header" && field == "header" && !sequence) ||
                        (field_type == "string" && field == "child_frame_id" && !sequence) ||
                        (sequence && (field == "transforms" || field == "poses"));
      const bool names_a_frame = is_stamped(field_type) || field.find("frame") != std::string::npos;
      if (names_a_frame && !read && type != "std_msgs::msg::Header")
        unread.push_back(type + "." + field);
    }
  }
  EXPECT_TRUE(unread.empty()) << "fields that name frames but frame_ids.hpp does not read: "
                              << ::testing::PrintToString(unread);
}

TEST(PublishObserver, SeesEveryPublicationOnEveryTopicThoseCreatedLaterIncluded) {
  RuntimeOptions options;
  options.enable_dds = false;
  options.diagnostics_period = Duration(0);
  Runtime runtime(options);
  auto& ctx = runtime.create_context("test");
  auto scans = ctx.create_publisher<sensor_msgs::msg::LaserScan>("scan");
  std::mutex mutex;
  std::map<std::string, Ids> seen;  // topic -> frame ids, in order
  std::map<std::string, std::string> types;
  runtime.observe_publications([&](const TopicChannel& channel, const ErasedMessage& message) {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& id : channel.frame_ids(message)) seen[channel.topic()].push_back(id);
    types[channel.topic()] = channel.type_name();
  });
  auto odom = ctx.create_publisher<nav_msgs::msg::Odometry>("odom");  // after the observer
  auto chatter = ctx.create_publisher<std_msgs::msg::String>("chatter");
  runtime.start(false);

  sensor_msgs::msg::LaserScan s;
  s.header().frame_id("laser");
  scans->publish(s);
  nav_msgs::msg::Odometry o;
  o.header().frame_id("odom");
  o.child_frame_id("base_link");
  odom->publish(o);
  chatter->publish(std_msgs::msg::String());
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(seen["scan"], Ids{"laser"});
    EXPECT_EQ(seen["odom"], (Ids{"odom", "base_link"}));
    EXPECT_TRUE(seen["chatter"].empty());
    EXPECT_EQ(types["chatter"], "std_msgs/msg/String") << "seen, though it names no frame";
  }
  runtime.observe_publications(nullptr);
  scans->publish(s);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(seen["scan"].size(), 1u) << "no observer: nothing seen";
  runtime.stop();
}

}  // namespace
}  // namespace mavi
