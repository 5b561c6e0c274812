#pragma once
// delta-belt's DDS side: publishes each object of the belt model (belt_model.hpp) on
// delta/belt/objects when it appears, stamped with the wall clock.

#include <cstdint>

#include "Belt.h"
#include "BeltPubSubTypes.h"
#include "belt_model.hpp"
#include "dds/endpoint.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"

namespace delta::belt {

/// The IDL sample of an object seen at stamp_s [s since the Unix epoch] (the one conversion of
/// the service).
idl::BeltObject to_idl(const BeltConfig& c, const ObjectSighting& o, double stamp_s);

class BeltService {
 public:
  /// `config` must have passed validate().
  BeltService(dds::Participant& participant, BeltConfig config);
  BeltService(const BeltService&) = delete;
  BeltService& operator=(const BeltService&) = delete;

  /// Publishes objects on schedule until `count` is reached (then waits at most 1 s for the
  /// readers' acknowledgments) or shutdown is requested (it waits in steps of at most 0.1 s, so a
  /// signal ends it at once).
  void run(dds::ShutdownSignal& shutdown);

  std::uint64_t published() const { return published_; }

 private:
  BeltConfig config_;
  dds::Writer<idl::BeltObjectPubSubType> writer_;
  std::uint64_t published_ = 0;
};

}  // namespace delta::belt
