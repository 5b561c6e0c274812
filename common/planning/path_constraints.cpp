#include "planning/path_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "math/kinematics.hpp"
#include "planning/config.hpp"
#include "planning/json.hpp"

namespace delta::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// A margin above -kEpsilon counts as met: the ends of the path sit exactly on the station
/// planes and the corridor axes, up to rounding.
constexpr double kEpsilon_m = 1e-9;
/// The workspace margin of an unreachable sample: this far beyond the required margin [m].
constexpr double kUnreachable_m = 0.01;
constexpr double kLengthScale_m = 1e-3;
/// The search grid checks the workspace and passive joints on every 8th sample (they vary slowly
/// along a path; the position constraints use every sample). The dense check uses all.
constexpr int kGridPassiveStride = 8;            // violation: 1 unit per mm
constexpr double kAngleScale_rad = kPi / 180.0;  // violation: 1 unit per degree

bool is_angle(PathConstraint c) {
  return c == PathConstraint::swing || c == PathConstraint::bend;
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

}  // namespace

const char* to_string(PathConstraint c) {
  switch (c) {
    case PathConstraint::depart:
      return "depart";
    case PathConstraint::approach:
      return "approach";
    case PathConstraint::floor:
      return "floor";
    case PathConstraint::clearance:
      return "clearance";
    case PathConstraint::workspace:
      return "workspace";
    case PathConstraint::swing:
      return "swing";
    case PathConstraint::bend:
      return "bend";
  }
  return "?";
}

PathTolerances resolved_tolerances(const DeltaGeometry& g, const PathTolerances& t) {
  PathTolerances r = t;
  if (r.swing_max_rad < 0)
    r.swing_max_rad = std::asin(std::min(1.0, g.upper_arm() / g.lower_arm()));
  if (r.bend_min_rad < 0) r.bend_min_rad = deg2rad(10.0);
  if (r.bend_max_rad < 0) r.bend_max_rad = deg2rad(170.0);
  return r;
}

PassiveState passive_state(const DeltaGeometry& g, const Vec3& p) {
  PassiveState s;
  Vec3 q;
  if (inverse_kinematics_fast(g, p, q) >= 0) return s;
  const double l1 = g.upper_arm(), l2 = g.lower_arm();
  s.reachable = true;
  s.reach_margin_m = kInf;
  s.bend_min_rad = kInf;
  s.bend_max_rad = -kInf;
  for (int i = 0; i < 3; ++i) {
    const Vec3& e = g.arm_axis(i);
    const Vec3 tangent(-e.y(), e.x(), 0.0);  // z x e: normal of the arm's plane
    // Wrist relative to the shoulder S = r e.
    const Vec3 a = p + (g.platform_radius() - g.base_radius()) * e;
    const double off = a.dot(tangent);
    const Vec3 in_plane = a - off * tangent;
    const double rho = std::sqrt(std::max(0.0, l2 * l2 - off * off));
    const double d = in_plane.norm();
    s.reach_margin_m = std::min(s.reach_margin_m, std::min(l1 + rho - d, d - std::abs(l1 - rho)));
    s.swing_rad = std::max(s.swing_rad, std::asin(std::min(1.0, std::abs(off) / l2)));
    const Vec3 upper = l1 * (std::cos(q[i]) * e - std::sin(q[i]) * Vec3::UnitZ());
    const Vec3 lower = in_plane - upper;
    const double c = upper.dot(lower) / (l1 * std::max(1e-300, lower.norm()));
    const double bend = std::acos(std::clamp(c, -1.0, 1.0));
    s.bend_min_rad = std::min(s.bend_min_rad, bend);
    s.bend_max_rad = std::max(s.bend_max_rad, bend);
  }
  return s;
}

PathMetrics check_path(const DeltaGeometry& g, const PickRequest& pick,
                       const std::vector<double>& t, const std::vector<Vec3>& p, double tighten,
                       std::vector<std::array<double, kPathConstraintCount>>* series,
                       int passive_stride) {
  PathMetrics m;
  if (!pick.enabled) return m;
  m.checked = true;
  const PathTolerances tol = resolved_tolerances(g, pick.tolerances);
  const double keep = 1.0 - tighten;
  const std::size_t n = std::min(t.size(), p.size());
  passive_stride = std::max(1, passive_stride);
  for (PathConstraintOutcome& c : m.constraints) c.margin = kInf;
  if (series) series->assign(n, {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN});
  if (n == 0) return m;

  const double z_depart = pick.pick_m.z() + pick.lift_m;
  const double z_approach = pick.place_m.z() + pick.lower_m;
  const double z_clear = std::max(pick.pick_m.z(), pick.place_m.z()) + pick.clearance_m;
  const double z_floor = std::min(pick.pick_m.z(), pick.place_m.z()) - tol.floor_m;
  // The windows: depart until the path first reaches the lift height; approach after it last
  // leaves the lower height; transfer from the first to the last sample at the clearance height.
  std::size_t depart_end = n, approach_begin = n, clear_begin = n, clear_end = n;
  double z_max = -kInf;
  std::size_t z_max_k = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double z = p[k].z();
    if (z > z_max) z_max = z, z_max_k = k;
    if (depart_end == n && z >= z_depart) depart_end = k;
    if (z >= z_approach) approach_begin = k;
    if (z >= z_clear) {
      if (clear_begin == n) clear_begin = k;
      clear_end = k;
    }
  }
  const auto note = [&](PathConstraint c, double margin, std::size_t k) {
    PathConstraintOutcome& o = m.constraints[static_cast<std::size_t>(c)];
    if (margin < o.margin) {
      o.margin = margin;
      o.t_s = t[k];
      o.point_m = p[k];
    }
    if (series) (*series)[k][static_cast<std::size_t>(c)] = margin;
  };
  // A window the path never opens is a violation by the missing height, at the highest sample.
  if (depart_end == n) note(PathConstraint::depart, z_max - z_depart, z_max_k);
  if (approach_begin == n) note(PathConstraint::approach, z_max - z_approach, z_max_k);
  if (clear_begin == n) note(PathConstraint::clearance, z_max - z_clear, z_max_k);

  const Vec3& a = pick.pick_m;
  const Vec3& b = pick.place_m;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& x = p[k];
    if (k <= depart_end && depart_end != n)
      note(PathConstraint::depart, keep * tol.lateral_m - std::hypot(x.x() - a.x(), x.y() - a.y()),
           k);
    if (k >= approach_begin && approach_begin != n)
      note(PathConstraint::approach,
           keep * tol.lateral_m - std::hypot(x.x() - b.x(), x.y() - b.y()), k);
    note(PathConstraint::floor, x.z() - z_floor, k);
    if (clear_begin != n && k >= clear_begin && k <= clear_end)
      note(PathConstraint::clearance, x.z() - z_clear, k);
    if (k % static_cast<std::size_t>(passive_stride) != 0 && k + 1 != n) continue;
    const PassiveState s = passive_state(g, x);
    if (!s.reachable) {  // finite, so that a search's merits stay finite (the limits add 1+)
      note(PathConstraint::workspace, -(tol.workspace_margin_m + kUnreachable_m), k);
      continue;
    }
    note(PathConstraint::workspace, s.reach_margin_m - tol.workspace_margin_m / keep, k);
    note(PathConstraint::swing, keep * tol.swing_max_rad - s.swing_rad, k);
    note(PathConstraint::bend,
         std::min(s.bend_min_rad - tol.bend_min_rad / keep,
                  keep * tol.bend_max_rad - s.bend_max_rad),
         k);
  }
  double v = 0;
  for (int c = 0; c < kPathConstraintCount; ++c) {
    PathConstraintOutcome& o = m.constraints[static_cast<std::size_t>(c)];
    o.violated = o.margin < -kEpsilon_m;
    if (o.violated)
      v +=
          -o.margin / (is_angle(static_cast<PathConstraint>(c)) ? kAngleScale_rad : kLengthScale_m);
  }
  m.violation = std::isfinite(v) ? v : 1e300;
  return m;
}

PathMetrics check_path_grid(const DeltaGeometry& g, const PickRequest& pick,
                            const QuinticNurbs& curve, int samples_per_span, double tighten) {
  if (!pick.enabled) return {};
  thread_local std::vector<double> ts;
  thread_local std::vector<Vec3> ps;
  ts.clear();
  ps.clear();
  const std::vector<double>& knots = curve.times();
  const int m = std::max(2, samples_per_span);
  for (int i = 0; i < curve.span_count(); ++i) {
    const double t0 = knots[static_cast<std::size_t>(i)];
    const double t1 = knots[static_cast<std::size_t>(i) + 1];
    for (int k = i == 0 ? 0 : 1; k <= m; ++k) {
      const double tk = k == m ? t1 : t0 + (t1 - t0) * k / m;
      ts.push_back(tk);
      ps.push_back(curve.position(tk));
    }
  }
  return check_path(g, pick, ts, ps, tighten, nullptr, kGridPassiveStride);
}

std::string path_violation_text(const PathMetrics& m, const PickRequest& pick, PathConstraint c) {
  const PathConstraintOutcome& o = m[c];
  const std::string mm = std::isfinite(o.margin) ? fmt(-o.margin * 1e3) + " mm" : "unbounded";
  const std::string where = " at t = " + fmt(o.t_s, 6) + " s, point " + format_point(o.point_m);
  const double z_clear = std::max(pick.pick_m.z(), pick.place_m.z()) + pick.clearance_m;
  std::string what;
  switch (c) {
    case PathConstraint::depart:
      what = "depart: " + mm + " beyond the lateral tolerance of the vertical through the pick " +
             format_point(pick.pick_m) + " (or short of the lift height)";
      break;
    case PathConstraint::approach:
      what = "approach: " + mm +
             " beyond the lateral tolerance of the vertical through the place " +
             format_point(pick.place_m) + " (or short of the lower height)";
      break;
    case PathConstraint::floor:
      what = "floor: " + mm + " below the floor z = " +
             format_double(std::min(pick.pick_m.z(), pick.place_m.z()) - pick.tolerances.floor_m) +
             " m";
      break;
    case PathConstraint::clearance:
      what = "clearance: " + mm + " below the clearance height z = " + format_double(z_clear) +
             " m over the transfer";
      break;
    case PathConstraint::workspace:
      what = "workspace: " + mm + " short of the reach margin " +
             format_double(pick.tolerances.workspace_margin_m) + " m (or out of reach)";
      break;
    case PathConstraint::swing:
      what = "swing: passive joint swing " + fmt(rad2deg(-o.margin)) + " deg beyond its limit";
      break;
    case PathConstraint::bend:
      what = "bend: passive joint bend " + fmt(rad2deg(-o.margin)) + " deg beyond its limits";
      break;
  }
  return what + where;
}

std::string worst_path_violation(const PathMetrics& m, const PickRequest& pick) {
  if (!m.checked) return "";
  std::vector<std::pair<double, int>> violated;  // normalized amount, constraint
  for (int c = 0; c < kPathConstraintCount; ++c) {
    const PathConstraintOutcome& o = m.constraints[static_cast<std::size_t>(c)];
    if (o.violated)
      violated.emplace_back(
          -o.margin / (is_angle(static_cast<PathConstraint>(c)) ? kAngleScale_rad : kLengthScale_m),
          c);
  }
  std::stable_sort(violated.begin(), violated.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string text;
  for (const auto& [v, c] : violated)
    text +=
        (text.empty() ? "" : "; ") + path_violation_text(m, pick, static_cast<PathConstraint>(c));
  return text;
}

}  // namespace delta::planning
