#include "footprint_checkers.hpp"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "mavi/planner/path_check.hpp"

namespace mavi::planner::detail {

namespace ob = ompl::base;

Pose2D to_pose(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

void set_state(ob::State* state, const Pose2D& p) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  const double yaw = wrap_angle(p.yaw);
  s->setXY(p.x, p.y);
  s->setYaw(yaw >= M_PI ? yaw - 2 * M_PI : yaw);
}

FootprintValidityChecker::FootprintValidityChecker(const ob::SpaceInformationPtr& si,
                                                   const PlanningMap& map)
    : ob::StateValidityChecker(si), map_(map) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::APPROXIMATE;
}

bool FootprintValidityChecker::isValid(const ob::State* state) const {
  const Pose2D p = to_pose(state);
  return map_.valid(p.x, p.y, p.yaw);
}

double FootprintValidityChecker::clearance(const ob::State* state) const {
  const Pose2D p = to_pose(state);
  return map_.clearance(p.x, p.y) - map_.params().footprint.inscribed_radius();
}

FootprintMotionValidator::FootprintMotionValidator(const ob::SpaceInformationPtr& si,
                                                   const PlanningMap& map)
    : ob::MotionValidator(si), map_(map) {}

bool FootprintMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = motion_valid(map_, to_pose(s1), to_pose(s2));
  ok ? ++valid_ : ++invalid_;
  return ok;
}

bool FootprintMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                           std::pair<ob::State*, double>& last_valid) const {
  double t = 1;
  const bool ok = motion_valid(map_, to_pose(s1), to_pose(s2), &t);
  if (ok) {
    ++valid_;
    return true;
  }
  ++invalid_;
  last_valid.second = t;
  if (last_valid.first) {  // the very pose motion_valid found valid
    set_state(last_valid.first, interpolate(to_pose(s1), to_pose(s2), t));
  }
  return false;
}

}  // namespace mavi::planner::detail
