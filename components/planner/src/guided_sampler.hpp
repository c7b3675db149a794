#pragma once
// Samplers that favour the guide route (guide_route.hpp): with probability p a sample is a
// uniform point along the route moved by a Gaussian offset (σ = spread in x and in y) at a
// uniform heading, otherwise whatever the sampler it wraps would give — uniform for RRT* and
// PRM*, the informed set for Informed RRT* and BIT* (there a guided sample outside the informed
// set is redrawn, up to the sampler's attempt limit). Every region keeps a positive density, so
// the planners' probabilistic completeness and asymptotic optimality stand; the bias changes how
// fast they find the right doors, not what they converge to.
#include <memory>

#include <ompl/base/StateSampler.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/util/RandomNumbers.h>

#include "mavi/planner/guide_route.hpp"

namespace mavi::planner::detail {

struct Guide {
  GuideRoute route;  // grid frame
  double probability = 0;
  double spread_m = 1;
};

class GuidedStateSampler : public ompl::base::StateSampler {
 public:
  GuidedStateSampler(const ompl::base::StateSpace* space, std::shared_ptr<const Guide> guide);
  void sampleUniform(ompl::base::State* state) override;
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near,
                         double distance) override;
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean,
                      double stddev) override;

 private:
  std::shared_ptr<const Guide> guide_;
  ompl::base::StateSamplerPtr uniform_;
};

class GuidedInformedSampler : public ompl::base::InformedSampler {
 public:
  GuidedInformedSampler(const ompl::base::ProblemDefinitionPtr& problem, unsigned max_calls,
                        ompl::base::InformedSamplerPtr informed,
                        std::shared_ptr<const Guide> guide);
  bool sampleUniform(ompl::base::State* state, const ompl::base::Cost& max_cost) override;
  bool sampleUniform(ompl::base::State* state, const ompl::base::Cost& min_cost,
                     const ompl::base::Cost& max_cost) override;
  bool hasInformedMeasure() const override { return informed_->hasInformedMeasure(); }
  double getInformedMeasure(const ompl::base::Cost& current) const override {
    return informed_->getInformedMeasure(current);
  }
  double getInformedMeasure(const ompl::base::Cost& min_cost,
                            const ompl::base::Cost& max_cost) const override {
    return informed_->getInformedMeasure(min_cost, max_cost);
  }

 private:
  ompl::base::InformedSamplerPtr informed_;
  std::shared_ptr<const Guide> guide_;
  ompl::RNG rng_;
};

}  // namespace mavi::planner::detail
