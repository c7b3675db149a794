# The arm's named poses the operator station offers (mavi::OperatorStation, parameter named_poses;
# the page's `arm_named`): the tool point in base_link (m) and its roll, pitch, yaw (rad, as
# arm/pose_goal reads them: positive pitch lifts the tool; left out: 0). Each must be one the arm
# reaches: components/station/test/named_poses_test.cpp checks them against the manipulator's
# kinematics and params/mavi.urdf.
named_poses:
  - {name: ready, x: 0.55, y: -0.25, z: 0.55}              # the README's mavi_arm example
  - {name: high, x: 0.55, y: -0.25, z: 0.75}
  - {name: forward, x: 0.70, y: 0.0, z: 0.80}
  - {name: table, x: 0.65, y: 0.0, z: 0.60, pitch: -0.4}   # the tool looking down onto a table
  - {name: stow, x: 0.30, y: 0.30, z: 0.60, yaw: 1.57}  # folded in, the tool to the left
