#include "math/geometry.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "math/errors.hpp"

namespace delta {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void require_length(const char* field, double value) {
  if (!std::isfinite(value) || !(value > 0.0))
    throw std::invalid_argument(
        error_message(std::string("DeltaGeometry.") + field, number(value), "a finite number > 0 [m]"));
}

}  // namespace

// Checks: every length finite and positive; r_t < r (the moving platform is smaller than the
// base, as on every Delta robot: the arms then lean inwards and the working branch of Eq. 1 is the
// elbow-out one). No other relation is imposed; reachability is a per-point question.
DeltaGeometry::DeltaGeometry(double base_radius_m, double platform_radius_m, double upper_arm_m,
                             double lower_arm_m)
    : r_(base_radius_m), rt_(platform_radius_m), l1_(upper_arm_m), l2_(lower_arm_m) {
  require_length("base_radius (r)", r_);
  require_length("platform_radius (r_t)", rt_);
  require_length("upper_arm (L1)", l1_);
  require_length("lower_arm (L2)", l2_);
  if (!(rt_ < r_))
    throw std::invalid_argument(error_message("DeltaGeometry.platform_radius (r_t)",
                                              number(rt_) + " m",
                                              "a radius below base_radius (r) = " + number(r_) + " m"));
  for (std::size_t i = 0; i < 3; ++i) {
    beta_[i] = deg2rad(120.0 * static_cast<double>(i));
    // Exact values for the three axes (cos 120 deg = -1/2), so that arm symmetry is exact.
    const double c = i == 0 ? 1.0 : -0.5;
    const double s = i == 0 ? 0.0 : (i == 1 ? 1.0 : -1.0) * std::sqrt(3.0) / 2.0;
    axis_[i] = Vec3(c, s, 0.0);
  }
}

DeltaGeometry DeltaGeometry::paper_default() { return DeltaGeometry(0.200, 0.050, 0.500, 1.000); }

}  // namespace delta
