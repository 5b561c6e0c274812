#include "belt_service.hpp"

#include <algorithm>
#include <chrono>

#include "dds/bounded.hpp"
#include "dds/convert.hpp"
#include "dds/topics.hpp"

namespace delta::belt {

idl::BeltObject to_idl(const BeltConfig& c, const ObjectSighting& o, double stamp_s) {
  idl::BeltObject b;
  b.id(o.id);
  dds::assign_id(b.belt(), c.name, "belt");
  b.seed(c.seed);
  b.position_m(dds::to_idl(o.position_m));
  b.stamp_s(stamp_s);
  b.velocity_m_s(dds::to_idl(o.velocity_m_s));
  b.place_m(dds::to_idl(c.place_m));
  for (const std::string& t : c.tags) b.tags().push_back(dds::id<idl::MAX_NAME>(t, "tags"));
  return b;
}

BeltService::BeltService(dds::Participant& participant, BeltConfig config)
    : config_(std::move(config)),
      writer_(participant, dds::topics::kBeltObjects, dds::profiles::kReply) {}

void BeltService::run(dds::ShutdownSignal& shutdown) {
  using namespace std::chrono;
  const auto start_steady = steady_clock::now();
  const double start_wall_s = duration<double>(system_clock::now().time_since_epoch()).count();
  for (std::uint64_t id = 1; config_.count == 0 || id <= static_cast<std::uint64_t>(config_.count);
       ++id) {
    const ObjectSighting o = object_at(config_, id);
    // The schedule is the model's (id - 1) / rate: no drift from the time a write takes.
    const auto due =
        start_steady + duration_cast<steady_clock::duration>(duration<double>(o.offset_s));
    for (;;) {
      const auto now = steady_clock::now();
      if (now >= due) break;
      if (shutdown.wait_for(std::min(duration_cast<milliseconds>(due - now) + milliseconds(1),
                                     milliseconds(100))))
        return;
    }
    if (shutdown.requested()) return;
    writer_.write(to_idl(config_, o, start_wall_s + o.offset_s));
    ++published_;
  }
  // --count reached: let the matched readers have the last objects before the process exits.
  writer_.wait_for_acknowledgments(milliseconds(1000));
}

}  // namespace delta::belt
