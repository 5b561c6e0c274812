#pragma once
// The planner's lanes by admitted cost (docs/design.md, "Planner lanes"): a request whose search
// work is small goes to the light lane, which has its own threads, so a cheap plan or an invalid
// request is answered at once however many heavy plans are running.

#include <cstddef>

#include "PlanPubSubTypes.h"

namespace delta::planner_service {

inline constexpr std::size_t kHeavyLane = 0;
inline constexpr std::size_t kLightLane = 1;

/// Largest search work of a light request: population x (iterations + 1) x grid samples x
/// max(1, pareto_points) (the paper's task at population 50 x 50 iterations is 102 000).
inline constexpr double kLightSearchSamples = 250'000;

/// The search work of a request as the lanes count it; 0 for a request that is refused anyway.
double admitted_work(const idl::PlanRequest& request);

/// kLightLane for a request of at most kLightSearchSamples (or an invalid one), else kHeavyLane.
std::size_t lane_of(const idl::PlanRequest& request);

/// Largest population x (iterations + 1) of a belt pick served on the receiving thread.
inline constexpr long kInlinePickEvaluations = 400;

/// Whether a request is a warm-started stream pick, served on the thread that received it: a belt
/// pick of a stream with earlier answers (`stream_has_answers`), one population of at most
/// kInlinePickEvaluations, no Pareto front. It takes milliseconds (docs/design.md, "Latency of a
/// pick"), and a hand-off to a lane's thread would add a thread wake-up to every pick. Reads the
/// request's raw fields only (the handler validates them).
bool served_inline(const idl::PlanRequest& request, bool stream_has_answers);

}  // namespace delta::planner_service
