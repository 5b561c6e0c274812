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

bool served_inline(const idl::PlanRequest& request, bool stream_has_answers) {
  const long population = request.task().optimizer().population();
  const long iterations = request.task().optimizer().iterations();
  return request.belt().enabled() && stream_has_answers && request.pareto_points() == 0 &&
         request.islands().islands() <= 1 && population > 0 && iterations > 0 &&
         population <= kInlinePickEvaluations &&
         population * (iterations + 1) <= kInlinePickEvaluations;
}

}  // namespace delta::planner_service
