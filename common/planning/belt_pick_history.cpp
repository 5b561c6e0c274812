#include "planning/belt_pick_history.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace delta::planning {

BeltPickFeature belt_pick_feature(const BeltPickRequest& r) {
  BeltPickFeature f;
  f << r.object.at(r.start_time_s) - r.start_m, r.pick.place_m - r.start_m,
      r.object.velocity_m_s * 1.0;
  return f;
}

BeltPickHistory::BeltPickHistory(std::size_t per_stream, std::size_t streams)
    : per_stream_(per_stream), max_streams_(streams) {
  if (per_stream < 1 || streams < 1)
    throw std::invalid_argument("BeltPickHistory: per_stream and streams must be >= 1");
}

std::vector<BeltPickShape> BeltPickHistory::nearest(const std::string& stream,
                                                    const BeltPickRequest& r, std::size_t k) const {
  const auto s = std::find_if(streams_.begin(), streams_.end(),
                              [&](const Stream& x) { return x.id == stream; });
  if (s == streams_.end()) return {};
  const BeltPickFeature f = belt_pick_feature(r);
  std::vector<std::size_t> order(s->entries.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> d(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) d[i] = (s->entries[i].feature - f).norm();
  // Nearest first; among equals the newer (a higher index) first: a total order, so the same
  // history gives the same shapes.
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return d[a] != d[b] ? d[a] < d[b] : a > b; });
  std::vector<BeltPickShape> out;
  for (std::size_t i = 0; i < order.size() && out.size() < k; ++i)
    out.push_back(s->entries[order[i]].shape);
  return out;
}

void BeltPickHistory::record(const std::string& stream, const BeltPickRequest& r,
                             const BeltPickPlan& p) {
  if (!p.feasible) return;
  auto s = std::find_if(streams_.begin(), streams_.end(),
                        [&](const Stream& x) { return x.id == stream; });
  if (s == streams_.end()) {
    streams_.push_front(Stream{stream, {}});
    if (streams_.size() > max_streams_) streams_.pop_back();
  } else {
    streams_.splice(streams_.begin(), streams_, s);
  }
  std::vector<Entry>& e = streams_.front().entries;
  e.push_back(Entry{belt_pick_feature(r), p.shape});
  if (e.size() > per_stream_) e.erase(e.begin());
}

std::size_t BeltPickHistory::size(const std::string& stream) const {
  for (const Stream& s : streams_)
    if (s.id == stream) return s.entries.size();
  return 0;
}

}  // namespace delta::planning
