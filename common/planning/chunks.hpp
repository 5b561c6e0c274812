#pragma once
// A second core for short, latency-bound work (a belt pick's dense checks): the calling thread
// and one process-wide helper thread share the indices of a job, each taking the next free one.
// Which thread ran an index never changes the result: callers merge per-index results in index
// order (docs/design.md, "Latency of a pick").

#include <functional>

namespace delta::planning {

/// Runs body(i) for every i in [0, n), each exactly once, on the calling thread and on the helper
/// thread when the helper is idle (a caller never waits for another caller's job: a busy helper
/// leaves the whole job to the caller). Returns when every call has returned; the first exception
/// a call threw is rethrown here, and no further index is started after it.
void run_chunks(int n, const std::function<void(int)>& body);

}  // namespace delta::planning
