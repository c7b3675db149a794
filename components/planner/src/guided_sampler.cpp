#include "guided_sampler.hpp"

#include <algorithm>
#include <cmath>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>

namespace mavi::planner::detail {

namespace ob = ompl::base;

namespace {

// A point along the route, offset, clamped into the space's bounds; a uniform heading.
void sample_near_route(ompl::RNG& rng, const Guide& guide, const ob::StateSpace* space,
                       ob::State* state) {
  const auto [rx, ry] = guide.route.at(rng.uniformReal(0, guide.route.length()));
  const ob::RealVectorBounds& b = space->as<ob::SE2StateSpace>()->getBounds();
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(std::clamp(rx + rng.gaussian(0, guide.spread_m), b.low[0], b.high[0]),
           std::clamp(ry + rng.gaussian(0, guide.spread_m), b.low[1], b.high[1]));
  s->setYaw(rng.uniformReal(-M_PI, M_PI));
}

}  // namespace

GuidedStateSampler::GuidedStateSampler(const ob::StateSpace* space,
                                       std::shared_ptr<const Guide> guide)
    : ob::StateSampler(space),
      guide_(std::move(guide)),
      uniform_(space->allocDefaultStateSampler()) {}

void GuidedStateSampler::sampleUniform(ob::State* state) {
  if (!guide_->route.empty() && rng_.uniform01() < guide_->probability)
    sample_near_route(rng_, *guide_, space_, state);
  else
    uniform_->sampleUniform(state);
}

void GuidedStateSampler::sampleUniformNear(ob::State* state, const ob::State* near,
                                           double distance) {
  uniform_->sampleUniformNear(state, near, distance);
}

void GuidedStateSampler::sampleGaussian(ob::State* state, const ob::State* mean, double stddev) {
  uniform_->sampleGaussian(state, mean, stddev);
}

GuidedInformedSampler::GuidedInformedSampler(const ob::ProblemDefinitionPtr& problem,
                                             unsigned max_calls, ob::InformedSamplerPtr informed,
                                             std::shared_ptr<const Guide> guide)
    : ob::InformedSampler(problem, max_calls),
      informed_(std::move(informed)),
      guide_(std::move(guide)) {}

bool GuidedInformedSampler::sampleUniform(ob::State* state, const ob::Cost& max_cost) {
  return sampleUniform(state, opt_->identityCost(), max_cost);
}

// A guided sample counts if the cheapest solution through it (the objective's admissible
// heuristic) lies in [min_cost, max_cost), the set the informed sampler draws from.
bool GuidedInformedSampler::sampleUniform(ob::State* state, const ob::Cost& min_cost,
                                          const ob::Cost& max_cost) {
  if (!guide_->route.empty() && rng_.uniform01() < guide_->probability) {
    for (unsigned i = 0; i < numIters_; ++i) {
      sample_near_route(rng_, *guide_, space_.get(), state);
      const ob::Cost through = heuristicSolnCost(state);
      if (opt_->isCostBetterThan(through, max_cost) && !opt_->isCostBetterThan(through, min_cost))
        return true;
    }
  }
  return informed_->sampleUniform(state, min_cost, max_cost);
}

}  // namespace mavi::planner::detail
