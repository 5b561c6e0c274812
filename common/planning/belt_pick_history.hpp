#pragma once
// The shapes of a pick stream's last answers, for the warm start of its next pick (docs/design.md
// §3 "Warm start of a pick stream"): per stream the last `per_stream` picks, at most `streams`
// streams (the least recently used one goes first). Not thread-safe: its owner locks.

#include <cstddef>
#include <list>
#include <string>
#include <vector>

#include "planning/belt_pick.hpp"

namespace delta::planning {

/// Where a pick is, as the warm start compares picks [m]: the object relative to the start at the
/// start time, the place relative to the start, and the belt's velocity times 1 s.
using BeltPickFeature = Eigen::Matrix<double, 9, 1>;
BeltPickFeature belt_pick_feature(const BeltPickRequest& r);

class BeltPickHistory {
 public:
  static constexpr std::size_t kPerStream = 8;  ///< answers kept per stream
  static constexpr std::size_t kStreams = 64;   ///< streams kept
  static constexpr std::size_t kNearest = 3;    ///< shapes handed to a pick

  /// Throws std::invalid_argument unless both are >= 1.
  explicit BeltPickHistory(std::size_t per_stream = kPerStream, std::size_t streams = kStreams);

  /// The shapes of `stream`'s kept answers nearest to `r` (belt_pick_feature, Euclidean; ties:
  /// the newer first), at most `k`, nearest first; empty for an unknown stream.
  std::vector<BeltPickShape> nearest(const std::string& stream, const BeltPickRequest& r,
                                     std::size_t k = kNearest) const;
  /// Keeps a feasible answer's shape as the stream's newest (the stream becomes the most
  /// recently used; the oldest answer, and the least recently used stream, go when over).
  void record(const std::string& stream, const BeltPickRequest& r, const BeltPickPlan& p);

  std::size_t streams() const { return streams_.size(); }
  /// Answers kept for `stream`.
  std::size_t size(const std::string& stream) const;

 private:
  struct Entry {
    BeltPickFeature feature;
    BeltPickShape shape;
  };
  struct Stream {
    std::string id;
    std::vector<Entry> entries;  // oldest first
  };
  std::size_t per_stream_, max_streams_;
  std::list<Stream> streams_;  // most recently used first
};

}  // namespace delta::planning
