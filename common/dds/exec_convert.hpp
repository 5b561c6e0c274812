#pragma once
// IDL <-> sim conversions of the executor's messages (ExecuteRequest, ExecutionStatus,
// JointSetpoint, JointState), shared by the executor, the simulated robot and deltactl.

#include <string>
#include <vector>

#include "Execution.h"
#include "sim/execution.hpp"

namespace delta::exec {

/// An ExecuteRequest decoded and validated (not yet checked against the limits).
struct DecodedRequest {
  sim::ExecutionPlan plan;
  sim::ExecutionOptions options;
  double time_scale = 1.0;  ///< wall period = options.period_s * time_scale
  bool record_trace = false;
  std::string label;
  std::string chain_id;  ///< "" = standalone; else the chain it continues (docs/executor.md)
};

/// Accepted ranges of the request's scalar fields.
inline constexpr double kMinRateHz = 100.0, kMaxRateHz = 10000.0;
inline constexpr double kMinTimeScale = 0.05, kMaxTimeScale = 100.0;
inline constexpr double kDefaultResidualWindowS = 0.5;

/// Validates every field; throws planning::ConfigError naming the field, the value and the
/// allowed range. control_rate_hz 0 = 1000, time_scale 0 = 1, settle_time_s 0 = 0.5 s. With
/// belt_pick.enabled the pick plan (dds::belt_pick_from_idl, fields named "belt_pick.*") is the
/// plan and `trajectory` must be empty; chain_id: fewer than MAX_ID printable ASCII characters
/// without spaces.
DecodedRequest decode_request(const idl::ExecuteRequest& req);

/// Builds a request for a trajectory (key points + intervals) or a belt pick (plan.belt_pick)
/// with geometry and limits; chain_id "" = standalone.
idl::ExecuteRequest make_request(const sim::ExecutionPlan& plan, double time_scale,
                                 double rate_hz = 1000.0, double residual_window_s = 0.5,
                                 const std::string& label = {}, bool record_trace = false,
                                 const std::string& chain_id = {});

/// Fills the metric fields of a status from the execution's metrics.
void fill_metrics(idl::ExecutionStatus& st, const sim::ExecutionMetrics& m);

idl::ExecutionSample to_idl(const sim::ExecutionRow& r);
/// The rows of a status trace, at most `bound` of them: every `every`-th row and the last one
/// (`every` = 1 when they all fit).
std::vector<idl::ExecutionSample> trace_to_idl(const std::vector<sim::ExecutionRow>& rows,
                                               std::size_t bound, std::size_t& every);
/// Decodes a trace sample (err = q_cmd - q); throws std::invalid_argument on an unknown phase.
sim::ExecutionRow from_idl(const idl::ExecutionSample& s);
/// Decodes a whole trace.
std::vector<sim::ExecutionRow> rows_from_trace(const std::vector<idl::ExecutionSample>& trace);

/// Name of an execution state ("accepted", "refused", "running", "settling", "done", "stopped",
/// "failed").
const char* state_name(idl::ExecutionState s);
/// True for the states after which no further status comes.
bool is_final(idl::ExecutionState s);

}  // namespace delta::exec
