#pragma once
// OMPL's view of the planning map: the state validity checker is PlanningMap::valid, the motion
// validator is path_check's motion_valid — the same test the final path check applies, so what
// OMPL accepts passes it (planner.hpp).
#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include "mavi/geometry/pose2d.hpp"
#include "mavi/planner/planning_map.hpp"

namespace mavi::planner::detail {

Pose2D to_pose(const ompl::base::State* state);  // an SE2 state
// Sets an SE2 state to the pose, the heading in OMPL's SO(2) range [−π, π): wrap_angle() gives (−π,
// π], and a state at exactly π fails OMPL's bounds check, an assertion that aborts the process.
void set_state(ompl::base::State* state, const Pose2D& p);

class FootprintValidityChecker : public ompl::base::StateValidityChecker {
 public:
  FootprintValidityChecker(const ompl::base::SpaceInformationPtr& si, const PlanningMap& map);
  bool isValid(const ompl::base::State* state) const override;
  double clearance(const ompl::base::State* state) const override;

 private:
  const PlanningMap& map_;
};

class FootprintMotionValidator : public ompl::base::MotionValidator {
 public:
  FootprintMotionValidator(const ompl::base::SpaceInformationPtr& si, const PlanningMap& map);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  const PlanningMap& map_;
};

}  // namespace mavi::planner::detail
