#pragma once
// The simulated belt and vision system: objects appear at the belt's entry at a fixed rate, each
// at a seeded lateral offset, and move with the belt (along +x of the robot's base frame). Plain
// C++ (no DDS): the k-th object depends only on the configuration and k, so (seed, id) replays it.

#include <cstdint>
#include <string>
#include <vector>

#include "math/types.hpp"

namespace delta::belt {

/// The belt's parameters (the process's flags; ranges in validate()).
struct BeltConfig {
  std::string name = "belt1";  ///< the belt's name on the topic, 1-31 of [A-Za-z0-9._-]
  std::uint64_t seed = 1;      ///< seed of the lateral offsets
  double speed_m_s = 0.2;      ///< belt speed along +x [m/s], [0, 2]
  double rate_hz = 2.0;        ///< objects per second, (0, 50]
  double spread_m = 0.2;       ///< width of the lateral (y) band of objects [m], [0, 0.6]
  Vec3 entry_m = Vec3(-0.4, 0.15, -1.25);    ///< where objects appear: the band's centre [m]
  Vec3 place_m = Vec3(-0.02, -0.30, -1.25);  ///< the place target [m], reachable
  long long count = 0;                       ///< objects to publish, then stop; 0 = until stopped
  std::vector<std::string> tags;             ///< free labels, at most 4 of 1-31 characters
};

/// Checks every field; throws planning::ConfigError("--<flag>", value, allowed) for the first bad
/// one (the place target must be reachable with the paper's geometry).
void validate(const BeltConfig& c);

/// One object as the belt reports it.
struct ObjectSighting {
  std::uint64_t id = 0;            ///< 1, 2, ...
  double offset_s = 0;             ///< when it appears, from the belt's start [s]: (id - 1) / rate
  Vec3 position_m = Vec3::Zero();  ///< where it is then [m]
  Vec3 velocity_m_s = Vec3::Zero();  ///< belt velocity [m/s]
};

/// The id-th object (id >= 1): at the entry, y offset uniform in [-spread/2, spread/2] from
/// (seed, id) alone.
ObjectSighting object_at(const BeltConfig& c, std::uint64_t id);

}  // namespace delta::belt
