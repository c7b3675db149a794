// Every rule of PROTOCOL.md "Page -> station", one row each: what passes, with the values it gives,
// and what is refused, with the reason and the reply's `for`.
#include "mavi/station/control_message.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>

namespace mavi::station {
namespace {

ParseContext context() {
  ParseContext c;
  c.limits = ControlLimits{.max_linear_speed = 0.5,
                           .max_angular_speed = 1.5,
                           .max_arm_linear_speed = 0.2,
                           .max_arm_angular_speed = 1.0,
                           .max_gripper_force = 40};
  c.streams = {"headset/left", "headset/right", "stereo/left", "stereo/right"};
  c.named_poses = {"ready", "stow"};
  c.now = 1000.0;
  return c;
}

struct Refused {
  std::string text;
  std::optional<std::string> for_type;
  std::string reason_part;  // a piece of the reason
};

// What gtest shows of a case (in lists, too) instead of the struct's bytes; a failure shows the
// text itself.
void PrintTo(const Refused& r, std::ostream* os) { *os << "refused: " << r.reason_part; }

class Refusals : public ::testing::TestWithParam<Refused> {};

TEST_P(Refusals, AreRefusedWithAReason) {
  const Refused& r = GetParam();
  const ParseResult p = parse_control_message(r.text, context());
  EXPECT_FALSE(p.ok()) << r.text;
  EXPECT_EQ(p.type, r.for_type) << r.text;
  EXPECT_NE(p.reason.find(r.reason_part), std::string::npos)
      << r.text << " -> " << p.reason << " (expected '" << r.reason_part << "')";
}

const Refused kRefused[] = {
    // Not a message at all.
    {"", std::nullopt, "not JSON"},
    {"{", std::nullopt, "not JSON"},
    {"{\"type\":\"drive\",\"vx\":NaN,\"vy\":0,\"wz\":0}", std::nullopt, "not JSON"},
    {"{\"type\":\"drive\",\"vx\":Infinity,\"vy\":0,\"wz\":0}", std::nullopt, "not JSON"},
    {"[1,2]", std::nullopt, "not a JSON object"},
    {"\"drive\"", std::nullopt, "not a JSON object"},
    {"{}", std::nullopt, "no string 'type'"},
    {"{\"type\":3}", std::nullopt, "no string 'type'"},
    {"{\"type\":\"fly\"}", "fly", "unknown type 'fly'"},
    {"{\"type\":\"Drive\",\"vx\":0,\"vy\":0,\"wz\":0}", "Drive", "unknown type"},
    // Fields: missing, mistyped, unknown.
    {"{\"type\":\"drive\",\"vx\":0.1,\"vy\":0}", "drive", "missing field 'wz'"},
    {"{\"type\":\"drive\",\"vx\":\"0.1\",\"vy\":0,\"wz\":0}", "drive", "'vx' must be a number"},
    {"{\"type\":\"drive\",\"vx\":true,\"vy\":0,\"wz\":0}", "drive", "'vx' must be a number"},
    {"{\"type\":\"drive\",\"vx\":null,\"vy\":0,\"wz\":0}", "drive", "'vx' must be a number"},
    {"{\"type\":\"drive\",\"vx\":0,\"vy\":0,\"wz\":0,\"vz\":0}", "drive", "unknown field 'vz'"},
    {"{\"type\":\"drive\",\"vx\":0,\"vy\":0,\"Wz\":0}", "drive", "unknown field 'Wz'"},
    {"{\"type\":\"estop\",\"engaged\":1}", "estop", "'engaged' must be true or false"},
    {"{\"type\":\"estop\"}", "estop", "missing field 'engaged'"},
    {"{\"type\":\"cancel\",\"now\":true}", "cancel", "unknown field 'now'"},
    // NaN and Inf: as strings; a number beyond a double is no JSON nlohmann reads.
    {"{\"type\":\"drive\",\"vx\":\"NaN\",\"vy\":0,\"wz\":0}", "drive", "'vx' is NaN or Inf"},
    {"{\"type\":\"drive\",\"vx\":0,\"vy\":\"-Infinity\",\"wz\":0}", "drive", "'vy' is NaN or Inf"},
    {"{\"type\":\"goal\",\"x\":\"inf\",\"y\":0,\"yaw\":0}", "goal", "'x' is NaN or Inf"},
    {"{\"type\":\"drive\",\"vx\":1e400,\"vy\":0,\"wz\":0}", std::nullopt, "not JSON"},
    {"{\"type\":\"time\",\"t0\":\"nan\"}", "time", "'t0' is NaN or Inf"},
    // Ranges.
    {"{\"type\":\"drive\",\"vx\":0.51,\"vy\":0,\"wz\":0}", "drive", "max_linear_speed"},
    {"{\"type\":\"drive\",\"vx\":0,\"vy\":-0.6,\"wz\":0}", "drive", "'vy' = -0.6 is outside"},
    {"{\"type\":\"drive\",\"vx\":0,\"vy\":0,\"wz\":1.6}", "drive", "max_angular_speed"},
    {"{\"type\":\"arm_twist\",\"vx\":0,\"vy\":0,\"vz\":0.3,\"wx\":0,\"wy\":0,\"wz\":0}",
     "arm_twist", "max_arm_linear_speed"},
    {"{\"type\":\"arm_twist\",\"vx\":0,\"vy\":0,\"vz\":0,\"wx\":0,\"wy\":-1.1,\"wz\":0}",
     "arm_twist", "max_arm_angular_speed"},
    {"{\"type\":\"arm_pose\",\"x\":2.1,\"y\":0,\"z\":0.5,\"roll\":0,\"pitch\":0,\"yaw\":0}",
     "arm_pose", "'x' = 2.1 is outside [-2, 2] m"},
    {"{\"type\":\"arm_pose\",\"x\":0.5,\"y\":0,\"z\":0.5,\"roll\":7,\"pitch\":0,\"yaw\":0}",
     "arm_pose", "'roll' = 7"},
    {"{\"type\":\"arm_named\",\"name\":\"dance\"}", "arm_named", "'name' = 'dance' is none of"},
    {"{\"type\":\"gripper\",\"gripper\":\"hand\",\"action\":\"open\",\"force\":0}", "gripper",
     "'gripper' = 'hand'"},
    {"{\"type\":\"gripper\",\"gripper\":\"gripper\",\"action\":\"squeeze\",\"force\":0}", "gripper",
     "'action' = 'squeeze'"},
    {"{\"type\":\"gripper\",\"gripper\":\"gripper\",\"action\":\"close\",\"force\":41}", "gripper",
     "max_gripper_force"},
    {"{\"type\":\"gripper\",\"gripper\":\"gripper\",\"action\":\"close\",\"force\":-1}", "gripper",
     "'force' = -1"},
    {"{\"type\":\"head\",\"qw\":1.02,\"qx\":0,\"qy\":0,\"qz\":0,\"stamp\":1000}", "head",
     "not within 1 % of 1"},
    {"{\"type\":\"head\",\"qw\":0,\"qx\":0,\"qy\":0,\"qz\":0,\"stamp\":1000}", "head",
     "not within 1 % of 1"},
    {"{\"type\":\"head\",\"qw\":1,\"qx\":0,\"qy\":0,\"qz\":0,\"stamp\":997.9}", "head",
     "more than 2 s"},
    {"{\"type\":\"head\",\"qw\":1,\"qx\":0,\"qy\":0,\"qz\":0,\"stamp\":1002.5}", "head",
     "more than 2 s"},
    {"{\"type\":\"goal\",\"x\":1001,\"y\":0,\"yaw\":0}", "goal", "'x' = 1001"},
    {"{\"type\":\"goal\",\"x\":0,\"y\":0,\"yaw\":-6.3}", "goal", "'yaw' = -6.3"},
    {"{\"type\":\"painted\",\"stream\":\"stereo/left\",\"stamp\":100,\"paint\":111}", "painted",
     "outside [-1, 10] s"},
    {"{\"type\":\"painted\",\"stream\":\"stereo/left\",\"stamp\":100,\"paint\":98.9}", "painted",
     "outside [-1, 10] s"},
    {"{\"type\":\"painted\",\"stream\":\"top\",\"stamp\":100,\"paint\":100.1}", "painted",
     "'stream' = 'top'"},
    {"{\"type\":\"video\",\"streams\":\"stereo/left\"}", "video", "list of stream names"},
    {"{\"type\":\"video\",\"streams\":[\"stereo/left\",1]}", "video", "list of stream names"},
    {"{\"type\":\"video\",\"streams\":[\"stereo/up\"]}", "video", "no stream 'stereo/up'"},
    {"{\"type\":\"video\",\"streams\":[\"stereo/left\",\"stereo/left\"]}", "video", "named twice"},
    {"{\"type\":\"video\",\"streams\":[\"stereo/left\",\"stereo/right\",\"headset/left\"]}",
     "video", "at most 2"},
    {"{\"type\":\"control\",\"action\":\"steal\"}", "control", "'action' = 'steal'"},
    {"{\"type\":\"control\",\"action\":\"hand_over\"}", "control", "missing field 'to'"},
    {"{\"type\":\"control\",\"action\":\"hand_over\",\"to\":1.5}", "control", "a client id"},
    {"{\"type\":\"control\",\"action\":\"hand_over\",\"to\":-2}", "control", "a client id"},
    {"{\"type\":\"control\",\"action\":\"take\",\"to\":2}", "control", "hand_over only"},
};

// Named by row and the type refused (gtest would name them by their bytes, pointers included: a
// different test name in every build).
INSTANTIATE_TEST_SUITE_P(PageToStation, Refusals, ::testing::ValuesIn(kRefused),
                         [](const ::testing::TestParamInfo<Refused>& info) {
                           return "Row" + std::to_string(info.index) + "_" +
                                  info.param.for_type.value_or("untyped");
                         });

TEST(ControlMessage, AFrameOver64KiBIsRefusedUnparsed) {
  std::string text = "{\"type\":\"cancel\"}";
  text.append(kMaxControlBytes - text.size() + 1, ' ');
  const ParseResult p = parse_control_message(text, context());
  EXPECT_FALSE(p.ok());
  EXPECT_FALSE(p.type);
  EXPECT_NE(p.reason.find("over the 64 KiB limit"), std::string::npos) << p.reason;
  text.pop_back();  // exactly 64 KiB: whitespace around JSON is JSON
  EXPECT_TRUE(parse_control_message(text, context()).ok());
}

template <class T>
T parsed(const std::string& text) {
  const ParseResult p = parse_control_message(text, context());
  EXPECT_TRUE(p.ok()) << text << " -> " << p.reason;
  if (!p.ok()) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(*p.command)) << text;
  return std::holds_alternative<T>(*p.command) ? std::get<T>(*p.command) : T{};
}

TEST(ControlMessage, ValidMessagesGiveTheirValues) {
  EXPECT_EQ(parsed<TimeSync>(R"({"type":"time","t0":12.5})").t0, 12.5);
  EXPECT_EQ(
      parsed<VideoSelect>(R"({"type":"video","streams":["headset/left","headset/right"]})").streams,
      (std::vector<std::string>{"headset/left", "headset/right"}));
  EXPECT_TRUE(parsed<VideoSelect>(R"({"type":"video","streams":[]})").streams.empty());
  const auto painted =
      parsed<Painted>(R"({"type":"painted","stream":"stereo/right","stamp":100,"paint":100.05})");
  EXPECT_EQ(painted.stream, "stereo/right");
  EXPECT_NEAR(painted.paint - painted.stamp, 0.05, 1e-9);
  const auto drive = parsed<Drive>(R"({"type":"drive","vx":0.5,"vy":-0.5,"wz":-1.5})");
  EXPECT_EQ(drive.vx, 0.5);
  EXPECT_EQ(drive.vy, -0.5);
  EXPECT_EQ(drive.wz, -1.5);
  EXPECT_EQ(parsed<Drive>(R"({"wz":0,"vy":0,"type":"drive","vx":0})").vx, 0);  // any key order
  EXPECT_EQ(parsed<Drive>(R"({"type":"drive","vx":0,"vy":0,"wz":1})").wz, 1.0)
      << "an integer is a number";
  const auto twist =
      parsed<ArmTwist>(R"({"type":"arm_twist","vx":0.1,"vy":0,"vz":-0.2,"wx":0,"wy":1,"wz":0})");
  EXPECT_EQ(twist.vz, -0.2);
  EXPECT_EQ(twist.wy, 1);
  const auto pose = parsed<ArmPoseGoal>(
      R"({"type":"arm_pose","x":0.55,"y":-0.25,"z":0.55,"roll":0,"pitch":0.3,"yaw":-1})");
  EXPECT_EQ(pose.pitch, 0.3);
  EXPECT_EQ(parsed<ArmNamed>(R"({"type":"arm_named","name":"stow"})").name, "stow");
  const auto grip = parsed<GripperAction>(
      R"({"type":"gripper","gripper":"base_gripper","action":"close","force":40})");
  EXPECT_EQ(grip.gripper, "base_gripper");
  EXPECT_TRUE(grip.close);
  EXPECT_EQ(grip.force, 40);
  const auto head =
      parsed<HeadOrientation>(R"({"type":"head","qw":1.005,"qx":0,"qy":0,"qz":0,"stamp":1001.5})");
  EXPECT_DOUBLE_EQ(head.qw, 1.0) << "renormalized";
  EXPECT_EQ(head.stamp, 1001.5);
  const auto goal = parsed<NavGoal>(R"({"type":"goal","x":4,"y":7.25,"yaw":3.1})");
  EXPECT_EQ(goal.y, 7.25);
  parsed<NavCancel>(R"({"type":"cancel"})");
  EXPECT_TRUE(parsed<Estop>(R"({"type":"estop","engaged":true})").engaged);
  EXPECT_EQ(parsed<ControlRequest>(R"({"type":"control","action":"take"})").action,
            ControlRequest::Action::kTake);
  const auto hand = parsed<ControlRequest>(R"({"type":"control","action":"hand_over","to":7})");
  EXPECT_EQ(hand.action, ControlRequest::Action::kHandOver);
  EXPECT_EQ(hand.to, 7);
}

TEST(ControlMessage, OnlyTheDriverMovesTheRobotButAnyoneMayStopIt) {
  const auto command = [](const std::string& text) {
    return *parse_control_message(text, context()).command;
  };
  for (const char* driving :
       {R"({"type":"drive","vx":0,"vy":0,"wz":0})",
        R"({"type":"arm_twist","vx":0,"vy":0,"vz":0,"wx":0,"wy":0,"wz":0})",
        R"({"type":"arm_pose","x":0.5,"y":0,"z":0.5,"roll":0,"pitch":0,"yaw":0})",
        R"({"type":"arm_named","name":"ready"})",
        R"({"type":"gripper","gripper":"gripper","action":"open","force":0})",
        R"({"type":"head","qw":1,"qx":0,"qy":0,"qz":0,"stamp":1000})",
        R"({"type":"goal","x":0,"y":0,"yaw":0})", R"({"type":"cancel"})",
        R"({"type":"estop","engaged":false})"})
    EXPECT_TRUE(needs_driver(command(driving))) << driving;
  for (const char* anyone :
       {R"({"type":"estop","engaged":true})", R"({"type":"time","t0":0})",
        R"({"type":"video","streams":[]})", R"({"type":"control","action":"take"})",
        R"({"type":"painted","stream":"stereo/left","stamp":1,"paint":1.1})"})
    EXPECT_FALSE(needs_driver(command(anyone))) << anyone;
  EXPECT_STREQ(type_name(command(R"({"type":"arm_named","name":"ready"})")), "arm_named");
  EXPECT_STREQ(type_name(command(R"({"type":"control","action":"release"})")), "control");
}

}  // namespace
}  // namespace mavi::station
