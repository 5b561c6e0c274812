#include "belt_model.hpp"

#include <cmath>

#include "math/kinematics.hpp"
#include "planning/config.hpp"
#include "planning/json.hpp"

namespace delta::belt {

namespace {

std::string num(double v) {
  return planning::format_double(v);
}

std::string point_text(const Vec3& p) {
  return num(p.x()) + "," + num(p.y()) + "," + num(p.z());
}

bool finite(const Vec3& p) {
  return p.allFinite();
}

/// SplitMix64 (Steele, Lea, Flood 2014): one well-mixed 64-bit value per (seed, id).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

void validate(const BeltConfig& c) {
  using planning::ConfigError;
  const bool name_ok = !c.name.empty() && c.name.size() < 32 &&
                       c.name.find_first_not_of(
                           "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                           "0123456789._-") == std::string::npos;
  if (!name_ok)
    throw ConfigError("--name", "'" + c.name + "'", "1 to 31 letters, digits, '.', '_' or '-'");
  if (!(c.speed_m_s >= 0 && c.speed_m_s <= 2))
    throw ConfigError("--speed", num(c.speed_m_s), "a number in [0, 2] [m/s]");
  if (!(c.rate_hz > 0 && c.rate_hz <= 50))
    throw ConfigError("--rate", num(c.rate_hz), "a number in (0, 50] [objects/s]");
  if (!(c.spread_m >= 0 && c.spread_m <= 0.6))
    throw ConfigError("--spread", num(c.spread_m), "a number in [0, 0.6] [m]");
  if (!finite(c.entry_m)) throw ConfigError("--entry", point_text(c.entry_m), "finite X,Y,Z [m]");
  if (!finite(c.place_m)) throw ConfigError("--place", point_text(c.place_m), "finite X,Y,Z [m]");
  const IkResult ik = inverse_kinematics(DeltaGeometry::paper_default(), c.place_m);
  if (!ik.ok())
    throw ConfigError("--place", point_text(c.place_m),
                      "a point the robot reaches (paper geometry): " + ik.message, true);
  if (!(c.count >= 0 && c.count <= 1000000000))
    throw ConfigError("--count", std::to_string(c.count), "an integer in [0, 1000000000]");
  if (c.tags.size() > 4)
    throw ConfigError("--tags", std::to_string(c.tags.size()) + " tags", "at most 4");
  for (std::size_t i = 0; i < c.tags.size(); ++i)
    if (c.tags[i].empty() || c.tags[i].size() >= 32)
      throw ConfigError("--tags[" + std::to_string(i) + "]", "'" + c.tags[i] + "'",
                        "1 to 31 characters");
}

ObjectSighting object_at(const BeltConfig& c, std::uint64_t id) {
  ObjectSighting o;
  o.id = id;
  o.offset_s = static_cast<double>(id - 1) / c.rate_hz;
  // 53 random bits -> [0, 1).
  const double u = static_cast<double>(mix(c.seed ^ mix(id)) >> 11) * 0x1.0p-53;
  o.position_m = c.entry_m + Vec3(0, (u - 0.5) * c.spread_m, 0);
  o.velocity_m_s = Vec3(c.speed_m_s, 0, 0);
  return o;
}

}  // namespace delta::belt
