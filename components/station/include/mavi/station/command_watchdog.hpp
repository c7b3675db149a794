#pragma once
// The station's dead-man for one command stream (drive, arm_twist: PROTOCOL.md). The page sends
// 20 Hz while a key or trigger is held; if a moving command is followed by nothing for the timeout
// (a frozen tab, a cut link), or the stream is cut off (the driver's socket closes, the driver
// changes), the station publishes one zero and then nothing until the next command. Pure: it is
// given the times and says when the zero is due.
namespace mavi::station {

class CommandWatchdog {
 public:
  explicit CommandWatchdog(double timeout_s) : timeout_s_(timeout_s) {}

  // A command at `t`; `moving`: not all zero. A zero command disarms it: it is itself the stop.
  void command(double t, bool moving) {
    armed_ = moving;
    last_ = t;
  }

  // True once, when `now` is the timeout past the last moving command: publish the zero.
  bool expired(double now) {
    if (!armed_ || now - last_ < timeout_s_) return false;
    armed_ = false;
    return true;
  }

  // The stream is cut off: true if a moving command was the last one (publish the zero).
  bool cut() {
    const bool was = armed_;
    armed_ = false;
    return was;
  }

  bool armed() const { return armed_; }
  double timeout_s() const { return timeout_s_; }

 private:
  double timeout_s_;
  double last_ = 0;
  bool armed_ = false;
};

}  // namespace mavi::station
