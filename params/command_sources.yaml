# The base's command sources: the one list of them (components/locomotion/include/mavi/locomotion/
# command_sources.hpp). mavi::CollisionMonitor subscribes cmd_vel/<name> for each (cmd_vel and
# cmd_vel_stamped feed default_source) and passes every command on, checked, on
# cmd_vel_checked/<name>; mavi::Locomotion's mux takes those: the fresh command of the
# highest-priority source wins (ties: the one listed first); a command counts for its source's
# timeout from its arrival at the monitor. Both components read this file (parameter
# sources_file), so they cannot disagree on it.
default_source: teleop
sources:
  - {name: safety, priority: 100, timeout_s: 0.2}
  - {name: teleop, priority: 50, timeout_s: 0.2}
  - {name: navigation, priority: 10, timeout_s: 0.5}
