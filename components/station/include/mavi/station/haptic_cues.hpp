#pragma once
// When the operator should feel something (PROTOCOL.md `haptic`; the paper's armband vibrates, a
// gamepad rumbles here): a cue on contact, on a grasp, and while the base is slowed. Pure: fed with
// times and the robot's state, it says which cue to play now.
//
//  - contact: the force at the tool rises above contact_force_n. Once on the way up, then every
//    repeat_s while it stays up; it goes quiet only once the force falls below
//    (1 − hysteresis) · contact_force_n, so a force hovering at the threshold does not buzz on
//    every sample. Strength grows with the force: force / (2 · contact_force_n), at most 1.
//  - grasp: a gripper's `grasped` turns true (each gripper on its own).
//  - slow: every repeat_s while the collision monitor says the base is slowed (its state starts
//    with "slow").
#include <map>
#include <optional>
#include <string>

namespace mavi::station {

struct HapticCue {
  std::string cue;  // contact, grasp, slow
  double strength;  // 0-1
  int duration_ms;
};

struct HapticParams {
  double contact_force_n = 5.0;
  double hysteresis = 0.2;  // share of the threshold
  double repeat_s = 0.5;
};

class HapticCues {
 public:
  explicit HapticCues(HapticParams params = {}) : params_(params) {}

  std::optional<HapticCue> wrench(double t, double force_n);
  std::optional<HapticCue> gripper(const std::string& name, bool grasped);
  // The collision monitor's state text; the slow cue then comes from tick().
  void collision_state(const std::string& state);
  // Due repeats (slow) at `t`.
  std::optional<HapticCue> tick(double t);

 private:
  HapticParams params_;
  bool in_contact_ = false;
  double contact_cued_ = 0;
  std::map<std::string, bool> grasped_;
  bool slowed_ = false;
  double slow_cued_ = -1e9;
};

}  // namespace mavi::station
