#include "lanes.hpp"

#include <algorithm>
#include <exception>

#include "convert.hpp"
#include "planning/admission.hpp"

namespace delta::planner_service {

double admitted_work(const idl::PlanRequest& request) {
  try {
    const PlanJob job = job_from_request(request);
    planning::admission::check_task(job.config);
    return planning::admission::search_samples(job.config) * std::max(1, job.pareto_points);
  } catch (const std::exception&) {
    return 0;  // refused by the handler at once
  }
}

std::size_t lane_of(const idl::PlanRequest& request) {
  return admitted_work(request) <= kLightSearchSamples ? kLightLane : kHeavyLane;
}

}  // namespace delta::planner_service
