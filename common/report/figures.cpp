#include "report/figures.hpp"

#include "planning/path_constraints.hpp"
#include "math/kinematics.hpp"
#include "planning/plan_io.hpp"
#include "planning/safe_files.hpp"
#include "report/csv.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <locale>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace delta::report {
namespace fs = std::filesystem;
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
// Okabe-Ito colours: distinguishable with every common kind of colour blindness.
const char* const kJointColour[3] = {"#0072B2", "#D55E00", "#009E73"};
const char* const kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                "#E69F00", "#56B4E9", "#000000", "#F0E442"};
constexpr std::size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

/// Text output with '.' decimals whatever the locale.
class Text {
 public:
  Text() {
    os_.imbue(std::locale::classic());
    os_.precision(10);
  }
  template <class T>
  Text& operator<<(const T& v) {
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isnan(v)) {
        os_ << "NaN";  // gnuplot leaves a gap
        return *this;
      }
    }
    os_ << v;
    return *this;
  }
  std::string str() const { return os_.str(); }

 private:
  std::ostringstream os_;
};

void write_file(const std::string& path, const std::string& text) {
  planning::write_file_safely(path, text);  // temporary + rename, never through a symlink
}

std::string num(double v) {
  return (Text() << v).str();
}

std::string q(const std::string& s) {
  return gnuplot_quote(s);
}

/// Range [lo, hi] of several series, widened so that a flat one still shows.
std::pair<double, double> span(const std::vector<const Series*>& all, double min_width) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Series* s : all)
    for (double v : *s) {
      if (std::isnan(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo <= hi)) return {-1, 1};
  const double mid = 0.5 * (lo + hi);
  const double half = std::max(0.5 * (hi - lo) * 1.08, 0.5 * min_width);
  return {mid - half, mid + half};
}

const char* order_name(JointOrder o) {
  switch (o) {
    case JointOrder::angle:
      return "angle";
    case JointOrder::velocity:
      return "velocity";
    case JointOrder::acceleration:
      return "acceleration";
    case JointOrder::jerk:
      return "jerk";
  }
  return "?";
}
const char* order_unit(JointOrder o) {
  switch (o) {
    case JointOrder::angle:
      return "deg";
    case JointOrder::velocity:
      return "deg/s";
    case JointOrder::acceleration:
      return "deg/s^2";
    case JointOrder::jerk:
      return "deg/s^3";
  }
  return "?";
}
const Series3& order_series(const TrajectoryData& d, JointOrder o) {
  switch (o) {
    case JointOrder::angle:
      return d.q_rad;
    case JointOrder::velocity:
      return d.dq_rad_s;
    case JointOrder::acceleration:
      return d.ddq_rad_s2;
    case JointOrder::jerk:
      return d.dddq_rad_s3;
  }
  return d.q_rad;
}

// The 12 edges of each intermediate key point's offset box, as gnuplot line segments.
std::string box_edges(const std::vector<std::array<double, 3>>& kp, const std::array<double, 3>& h,
                      bool yz_only) {
  Text t;
  for (std::size_t i = 1; i + 1 < kp.size(); ++i) {
    const auto& c = kp[i];
    if (yz_only) {
      const double y0 = c[1] - h[1], y1 = c[1] + h[1], z0 = c[2] - h[2], z1 = c[2] + h[2];
      t << y0 << ' ' << z0 << '\n'
        << y1 << ' ' << z0 << '\n'
        << y1 << ' ' << z1 << '\n'
        << y0 << ' ' << z1 << '\n'
        << y0 << ' ' << z0 << "\n\n\n";
      continue;
    }
    auto corner = [&](int bits) {
      return std::array<double, 3>{c[0] + ((bits & 1) ? h[0] : -h[0]),
                                   c[1] + ((bits & 2) ? h[1] : -h[1]),
                                   c[2] + ((bits & 4) ? h[2] : -h[2])};
    };
    for (int a = 0; a < 8; ++a)
      for (int bit = 1; bit < 8; bit <<= 1) {
        const int b = a | bit;
        if (b == a) continue;
        const auto p = corner(a), r = corner(b);
        t << p[0] << ' ' << p[1] << ' ' << p[2] << '\n'
          << r[0] << ' ' << r[1] << ' ' << r[2] << "\n\n\n";
      }
  }
  return t.str();
}

bool has_box(const std::array<double, 3>& h) {
  return h[0] > 0 || h[1] > 0 || h[2] > 0;
}

}  // namespace

/// The path-constraint geometry of a pick request, for the path figures.
struct DoorLines {
  bool any = false;
  planning::PickRequest pick;
  double z_floor = 0, z_clear = 0, lateral = 0;
};
DoorLines door_lines(const ReportInput& in) {
  DoorLines d;
  if (!in.task || !in.task->pick_task) return d;
  d.any = true;
  d.pick = in.task->pick_task->pick;
  d.z_floor = std::min(d.pick.pick_m.z(), d.pick.place_m.z()) - d.pick.tolerances.floor_m;
  d.z_clear = std::max(d.pick.pick_m.z(), d.pick.place_m.z()) + d.pick.clearance_m;
  d.lateral = d.pick.tolerances.lateral_m;
  return d;
}

std::string optimized_label(const ReportInput& in) {
  std::string a = in.plan ? in.plan->algorithm : (in.task ? in.task->algorithm : "");
  for (auto& c : a) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return a.empty() || a == "NONE" ? "optimized" : "optimized (" + a + ")";
}

FigureWriter::FigureWriter(Gnuplot gnuplot, std::string out_dir, FigureOptions options)
    : gnuplot_(std::move(gnuplot)), out_dir_(fs::absolute(out_dir).string()), options_(options) {
  if (options_.width_px < 320 || options_.width_px > 4000)
    throw std::invalid_argument("figure width_px must be in [320, 4000], got " +
                                std::to_string(options_.width_px));
  if (options_.height_px < 240 || options_.height_px > 4000)
    throw std::invalid_argument("figure height_px must be in [240, 4000], got " +
                                std::to_string(options_.height_px));
  fs::create_directories(fs::path(out_dir_) / "gnuplot");
}

std::string FigureWriter::data_path(const std::string& name) const {
  return (fs::path(out_dir_) / "gnuplot" / name).string();
}

Figure FigureWriter::render(const std::string& name, const std::string& title,
                            const std::string& caption, const std::string& body, int height_px,
                            int width_px) const {
  Figure f{name + ".png", title, caption, width_px > 0 ? width_px : options_.width_px, height_px};
  Text s;
  s << "# " << title << " -- written by deltactl report; run from the report directory:\n"
    << "#   gnuplot gnuplot/" << name << ".gp\n";
  if (gnuplot_.terminal() == "pngcairo")
    s << "set terminal pngcairo size " << f.width_px << "," << f.height_px
      << " enhanced font 'DejaVu Sans,11' linewidth 1.2\n";
  else
    s << "set terminal png size " << f.width_px << "," << f.height_px << " enhanced\n";
  s << "set encoding utf8\n"
    << "set output " << q(f.file) << "\n"
    << "set grid lc rgb '#d8d8d8' lw 1\n"
    << "set key box opaque samplen 3 spacing 1.1\n"
    << "set border lw 1\n"
    << body << "unset output\n";
  const std::string script = data_path(name + ".gp");
  write_file(script, s.str());
  fs::remove(fs::path(out_dir_) / f.file);  // a stale picture must not pass for a new one
  gnuplot_.run(script, out_dir_, data_path(name + ".log"));
  if (!fs::exists(fs::path(out_dir_) / f.file) || fs::file_size(fs::path(out_dir_) / f.file) == 0)
    throw GnuplotError("gnuplot ran on " + script + " but wrote no " + f.file);
  return f;
}

Figure FigureWriter::joints(const ReportInput& in, JointOrder order) const {
  if (!in.optimized && !in.baseline)
    throw std::invalid_argument("joint figure needs trajectory.csv or baseline.csv");
  const std::string oname = order_name(order);
  const std::string unit = order_unit(order);
  const std::string name = "joints_" + oname;
  std::vector<const Series*> all;
  std::vector<Series> deg_storage;
  deg_storage.reserve(6);
  auto dump = [&](const TrajectoryData& d, const std::string& file) {
    const Series3& s = order_series(d, order);
    Text t;
    t << "# t_s q1 q2 q3 [" << unit << "] from " << d.path << "\n";
    for (std::size_t r = 0; r < d.t_s.size(); ++r)
      t << d.t_s[r] << ' ' << s[0][r] * kDeg << ' ' << s[1][r] * kDeg << ' ' << s[2][r] * kDeg
        << '\n';
    write_file(data_path(file), t.str());
    for (int j = 0; j < 3; ++j) {
      deg_storage.emplace_back(s[j]);
      for (double& v : deg_storage.back()) v *= kDeg;
      all.push_back(&deg_storage.back());
    }
  };
  const std::string opt_label = optimized_label(in);
  Text b;
  b << "set title " << q("Joint " + oname + " of the three driving arms") << "\n"
    << "set xlabel 'time t [s]'\n"
    << "set ylabel " << q("joint " + oname + " [" + unit + "]") << "\n"
    << "set key outside right top vertical\n"
    << "set xzeroaxis lt -1 lw 0.5\n";
  std::vector<std::string> plots;
  if (in.optimized) {
    dump(*in.optimized, name + "_optimized.dat");
    for (int j = 0; j < 3; ++j)
      plots.push_back(q("gnuplot/" + name + "_optimized.dat") +
                      " using 1:" + std::to_string(j + 2) + " with lines lw 2.2 dt 1 lc rgb " +
                      q(kJointColour[j]) + " title " +
                      q("joint " + std::to_string(j + 1) + ", " + opt_label));
  }
  if (in.baseline) {
    dump(*in.baseline, name + "_baseline.dat");
    for (int j = 0; j < 3; ++j)
      plots.push_back(q("gnuplot/" + name + "_baseline.dat") + " using 1:" + std::to_string(j + 2) +
                      " with lines lw 1.6 dt (8,5) lc rgb " + q(kJointColour[j]) + " title " +
                      q("joint " + std::to_string(j + 1) + ", baseline"));
  }
  // The limits: one pair of lines when the joints share them, else one pair per joint. When the
  // curves stay below 30 % of the limits, the axis follows the curves and the key names the
  // limit as off scale (otherwise the curves would be flat lines).
  auto [lo, hi] = span(all, 1e-6);
  double top_limit = 0;
  bool limits_on_scale = false;
  if (const auto limits = limits_of(in); order != JointOrder::angle && limits) {
    const auto& l = *limits;
    const auto& lim = order == JointOrder::velocity       ? l.velocity
                      : order == JointOrder::acceleration ? l.acceleration
                                                          : l.jerk;
    const bool same = lim[0] == lim[1] && lim[1] == lim[2];
    limits_on_scale =
        std::max(std::abs(lo), std::abs(hi)) >= 0.3 * std::min({lim[0], lim[1], lim[2]});
    const std::string off = limits_on_scale ? "" : " (off scale)";
    for (int j = 0; j < (same ? 1 : 3); ++j) {
      const std::string colour = same ? "#000000" : kJointColour[j];
      const std::string title =
          (same ? "limit ±" + num(lim[0]) + " " + unit
                : "joint " + std::to_string(j + 1) + " limit ±" + num(lim[j])) +
          off;
      plots.push_back(num(lim[j]) + " with lines lw 1.6 dt (2,4) lc rgb " + q(colour) + " title " +
                      q(title));
      plots.push_back(num(-lim[j]) + " with lines lw 1.6 dt (2,4) lc rgb " + q(colour) +
                      " notitle");
      top_limit = std::max(top_limit, lim[j]);
    }
  }
  if (top_limit > 0 && limits_on_scale) {
    lo = std::min(lo, -top_limit * 1.08);
    hi = std::max(hi, top_limit * 1.08);
  }
  b << "set yrange [" << lo << ":" << hi << "]\n"
    << "set autoscale xfix\n"
    << "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) b << (i ? ", \\\n     " : "") << plots[i];
  b << "\n";
  const char* fig = order == JointOrder::angle          ? "a"
                    : order == JointOrder::velocity     ? "b"
                    : order == JointOrder::acceleration ? "c"
                                                        : "d";
  const std::string caption =
      "Joint " + oname + " [" + unit + "] of the three driving arms against time; " +
      (in.optimized ? opt_label + " solid" : std::string()) +
      (in.optimized && in.baseline ? ", " : "") + (in.baseline ? "baseline dashed" : "") +
      (top_limit > 0 ? (limits_on_scale ? "; dotted: the limits"
                                        : "; the limits are off this scale (see the key)")
                     : "") +
      " (cf. the paper's Figs. 7" + fig + " and 9" + fig + ").";
  return render(name, "Joint " + oname, caption, b.str(), options_.height_px);
}

Figure FigureWriter::path_3d(const ReportInput& in) const {
  if (!in.optimized && !in.baseline)
    throw std::invalid_argument("path figure needs trajectory.csv or baseline.csv");
  const std::string name = "path_3d";
  const std::string opt_label = optimized_label(in);
  std::vector<std::string> plots;
  std::vector<const Series*> ax[3];
  auto dump = [&](const TrajectoryData& d, const std::string& file) {
    Text t;
    t << "# x_m y_m z_m from " << d.path << "\n";
    for (std::size_t r = 0; r < d.t_s.size(); ++r)
      t << d.p_m[0][r] << ' ' << d.p_m[1][r] << ' ' << d.p_m[2][r] << '\n';
    write_file(data_path(file), t.str());
    for (int a = 0; a < 3; ++a) ax[a].push_back(&d.p_m[a]);
  };
  if (in.baseline) {
    dump(*in.baseline, name + "_baseline.dat");
    plots.push_back(
        q("gnuplot/" + name + "_baseline.dat") +
        " using 1:2:3 with lines lw 1.8 dt (8,5) lc rgb '#555555' title 'baseline path'");
  }
  if (in.optimized) {
    dump(*in.optimized, name + "_optimized.dat");
    plots.push_back(q("gnuplot/" + name + "_optimized.dat") +
                    " using 1:2:3 with lines lw 2.4 lc rgb '#0072B2' title " +
                    q(opt_label + " path"));
  }
  Series kp_axes[3], okp_axes[3];
  if (in.task && !in.task->key_points_m.empty()) {
    const auto& kp = in.task->key_points_m;
    Text t;
    for (std::size_t i = 0; i < kp.size(); ++i) {
      t << kp[i][0] << ' ' << kp[i][1] << ' ' << kp[i][2] << " p" << (i + 1) << '\n';
      for (int a = 0; a < 3; ++a) kp_axes[a].push_back(kp[i][a]);
    }
    write_file(data_path(name + "_key_points.dat"), t.str());
    if (has_box(in.task->offset_box_m)) {
      write_file(data_path(name + "_boxes.dat"), box_edges(kp, in.task->offset_box_m, false));
      plots.push_back(q("gnuplot/" + name + "_boxes.dat") +
                      " using 1:2:3 with lines lw 1 lc rgb '#E69F00' title " +
                      q("offset box ±(" + num(in.task->offset_box_m[0]) + ", " +
                        num(in.task->offset_box_m[1]) + ", " + num(in.task->offset_box_m[2]) +
                        ") m"));
      for (std::size_t i = 1; i + 1 < kp.size(); ++i)
        for (int a = 0; a < 3; ++a) {
          kp_axes[a].push_back(kp[i][a] - in.task->offset_box_m[a]);
          kp_axes[a].push_back(kp[i][a] + in.task->offset_box_m[a]);
        }
    }
    plots.push_back(
        q("gnuplot/" + name + "_key_points.dat") +
        " using 1:2:3 with points pt 7 ps 1.4 lc rgb '#000000' title 'key points (requested)'");
    plots.push_back(q("gnuplot/" + name + "_key_points.dat") +
                    " using 1:2:3:4 with labels offset 1.2,0.8 font ',10' notitle");
    for (int a = 0; a < 3; ++a) ax[a].push_back(&kp_axes[a]);
  }
  if (in.plan && !in.plan->key_points_m.empty() && in.optimized) {
    const auto& kp = in.plan->key_points_m;
    Text t;
    for (const auto& p : kp) {
      t << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      for (int a = 0; a < 3; ++a) okp_axes[a].push_back(p[a]);
    }
    write_file(data_path(name + "_optimized_key_points.dat"), t.str());
    plots.push_back(q("gnuplot/" + name + "_optimized_key_points.dat") +
                    " using 1:2:3 with points pt 6 ps 1.8 lw 2 lc rgb '#D55E00' title 'key points "
                    "(optimized)'");
    for (int a = 0; a < 3; ++a) ax[a].push_back(&okp_axes[a]);
  }
  if (const DoorLines d = door_lines(in); d.any) {
    const Vec3& a = d.pick.pick_m;
    const Vec3& c = d.pick.place_m;
    Text t;  // blocks separated by blank lines: corridors, clearance, floor
    t << a.x() << ' ' << a.y() << ' ' << a.z() << '\n'
      << a.x() << ' ' << a.y() << ' ' << a.z() + d.pick.lift_m << "\n\n\n";
    t << c.x() << ' ' << c.y() << ' ' << c.z() << '\n'
      << c.x() << ' ' << c.y() << ' ' << c.z() + d.pick.lower_m << "\n\n\n";
    t << a.x() << ' ' << a.y() << ' ' << d.z_clear << '\n'
      << c.x() << ' ' << c.y() << ' ' << d.z_clear << "\n\n\n";
    t << a.x() << ' ' << a.y() << ' ' << d.z_floor << '\n'
      << c.x() << ' ' << c.y() << ' ' << d.z_floor << '\n';
    write_file(data_path(name + "_constraints.dat"), t.str());
    const std::string f = q("gnuplot/" + name + "_constraints.dat");
    plots.push_back(f + " index 0:1 using 1:2:3 with lines lw 3 lc rgb '#009E73' title " +
                    q("vertical corridors (±" + num(d.lateral * 1e3) + " mm)"));
    plots.push_back(f + " index 2 using 1:2:3 with lines lw 1.5 dt (4,3) lc rgb '#CC79A7' title " +
                    q("clearance z = " + num(d.z_clear) + " m"));
    plots.push_back(f + " index 3 using 1:2:3 with lines lw 1.5 lc rgb '#000000' title " +
                    q("floor z = " + num(d.z_floor) + " m"));
  }
  double widest = 0;
  std::pair<double, double> r[3];
  for (int a = 0; a < 3; ++a) {
    r[a] = span(ax[a], 0);
    widest = std::max(widest, r[a].second - r[a].first);
  }
  for (int a = 0; a < 3; ++a) r[a] = span(ax[a], 0.2 * widest);
  Text b;
  b << "set title 'Cartesian path of the moving platform'\n"
    << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]' rotate parallel\n"
    << "set xrange [" << r[0].first << ":" << r[0].second << "]\n"
    << "set yrange [" << r[1].first << ":" << r[1].second << "]\n"
    << "set zrange [" << r[2].first << ":" << r[2].second << "]\n"
    << "set xtics 0.05\nset ticslevel 0\nset view 64, 24, 1.15, 1.1\n"
    << "set key at screen 0.99, 0.90 right top vertical opaque\n"
    << "splot ";
  for (std::size_t i = 0; i < plots.size(); ++i) b << (i ? ", \\\n      " : "") << plots[i];
  b << "\n";
  return render(name, "Cartesian path (3-D)",
                "The moving platform's path in 3-D [m]: baseline dashed, " + opt_label +
                    " solid, the requested key points with their offset boxes (cf. the paper's "
                    "Figs. 10a and 11a).",
                b.str(), options_.height_px);
}

Figure FigureWriter::path_yoz(const ReportInput& in) const {
  if (!in.optimized && !in.baseline)
    throw std::invalid_argument("path figure needs trajectory.csv or baseline.csv");
  const std::string name = "path_yoz";
  const std::string opt_label = optimized_label(in);
  std::vector<std::string> plots;
  std::vector<const Series*> ay, az;
  auto dump = [&](const TrajectoryData& d, const std::string& file) {
    Text t;
    t << "# y_m z_m from " << d.path << "\n";
    for (std::size_t r = 0; r < d.t_s.size(); ++r) t << d.p_m[1][r] << ' ' << d.p_m[2][r] << '\n';
    write_file(data_path(file), t.str());
    ay.push_back(&d.p_m[1]);
    az.push_back(&d.p_m[2]);
  };
  if (in.baseline) {
    dump(*in.baseline, name + "_baseline.dat");
    plots.push_back(q("gnuplot/" + name + "_baseline.dat") +
                    " using 1:2 with lines lw 1.8 dt (8,5) lc rgb '#555555' title 'baseline path'");
  }
  if (in.optimized) {
    dump(*in.optimized, name + "_optimized.dat");
    plots.push_back(q("gnuplot/" + name + "_optimized.dat") +
                    " using 1:2 with lines lw 2.4 lc rgb '#0072B2' title " +
                    q(opt_label + " path"));
  }
  Series ky, kz, oy, oz;
  if (in.task && !in.task->key_points_m.empty()) {
    const auto& kp = in.task->key_points_m;
    const auto& h = in.task->offset_box_m;
    Text t;
    for (std::size_t i = 0; i < kp.size(); ++i) {
      t << kp[i][1] << ' ' << kp[i][2] << " p" << (i + 1) << '\n';
      ky.push_back(kp[i][1]);
      kz.push_back(kp[i][2]);
      if (i > 0 && i + 1 < kp.size()) {
        ky.push_back(kp[i][1] - h[1]);
        ky.push_back(kp[i][1] + h[1]);
        kz.push_back(kp[i][2] - h[2]);
        kz.push_back(kp[i][2] + h[2]);
      }
    }
    write_file(data_path(name + "_key_points.dat"), t.str());
    if (h[1] > 0 || h[2] > 0) {
      write_file(data_path(name + "_boxes.dat"), box_edges(kp, h, true));
      plots.push_back(q("gnuplot/" + name + "_boxes.dat") +
                      " using 1:2 with lines lw 1.2 lc rgb '#E69F00' title " +
                      q("offset box ±" + num(h[1]) + " m (y), ±" + num(h[2]) + " m (z)"));
    }
    plots.push_back(
        q("gnuplot/" + name + "_key_points.dat") +
        " using 1:2 with points pt 7 ps 1.4 lc rgb '#000000' title 'key points (requested)'");
    plots.push_back(q("gnuplot/" + name + "_key_points.dat") +
                    " using 1:2:3 with labels offset 1.6,0.9 font ',10' notitle");
    ay.push_back(&ky);
    az.push_back(&kz);
  }
  if (in.plan && !in.plan->key_points_m.empty() && in.optimized) {
    Text t;
    for (const auto& p : in.plan->key_points_m) {
      t << p[1] << ' ' << p[2] << '\n';
      oy.push_back(p[1]);
      oz.push_back(p[2]);
    }
    write_file(data_path(name + "_optimized_key_points.dat"), t.str());
    plots.push_back(
        q("gnuplot/" + name + "_optimized_key_points.dat") +
        " using 1:2 with points pt 6 ps 1.8 lw 2 lc rgb '#D55E00' title 'key points (optimized)'");
    ay.push_back(&oy);
    az.push_back(&oz);
  }
  Series dy, dz;
  if (const DoorLines d = door_lines(in); d.any) {
    const Vec3& a = d.pick.pick_m;
    const Vec3& c = d.pick.place_m;
    const double y0 = std::min(a.y(), c.y()) - 0.05, y1 = std::max(a.y(), c.y()) + 0.05;
    Text t;  // blocks: the corridors' edges, the clearance over the transfer, the floor
    for (const auto& [s, h] : {std::pair<Vec3, double>{a, d.pick.lift_m},
                               std::pair<Vec3, double>{c, d.pick.lower_m}})
      for (double side : {-1.0, 1.0})
        t << s.y() + side * d.lateral << ' ' << s.z() << '\n'
          << s.y() + side * d.lateral << ' ' << s.z() + h << "\n\n";
    t << '\n' << a.y() << ' ' << d.z_clear << '\n' << c.y() << ' ' << d.z_clear << "\n\n\n";
    t << y0 << ' ' << d.z_floor << '\n' << y1 << ' ' << d.z_floor << '\n';
    write_file(data_path(name + "_constraints.dat"), t.str());
    const std::string f = q("gnuplot/" + name + "_constraints.dat");
    plots.push_back(f + " index 0 using 1:2 with lines lw 2 lc rgb '#009E73' title " +
                    q("vertical corridors (±" + num(d.lateral * 1e3) + " mm, lift " +
                      num(d.pick.lift_m) + " m, lower " + num(d.pick.lower_m) + " m)"));
    plots.push_back(f + " index 1 using 1:2 with lines lw 1.5 dt (4,3) lc rgb '#CC79A7' title " +
                    q("clearance z = " + num(d.z_clear) + " m"));
    plots.push_back(f + " index 2 using 1:2 with lines lw 1.5 lc rgb '#000000' title " +
                    q("floor z = " + num(d.z_floor) + " m"));
    dy = {y0, y1};
    dz = {d.z_floor, d.z_clear};
    ay.push_back(&dy);
    az.push_back(&dz);
  }
  const auto ry = span(ay, 0.02), rz = span(az, 0.02);
  Text b;
  b << "set title 'Path in the YOZ plane'\n"
    << "set xlabel 'y [m]'\nset ylabel 'z [m]'\n"
    << "set xrange [" << ry.first << ":" << ry.second << "]\n"
    << "set yrange [" << rz.first << ":" << rz.second + 0.25 * (rz.second - rz.first) << "]\n"
    << "set key inside top center horizontal maxrows 2\n"
    << "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) b << (i ? ", \\\n     " : "") << plots[i];
  b << "\n";
  return render(
      name, "Path in the YOZ plane",
      "The path seen along x (y against z [m]): baseline dashed, " + opt_label +
          " solid, key points and their offset boxes (cf. the paper's Figs. 10b and 11b).",
      b.str(), options_.height_px);
}

Figure FigureWriter::path_margins(const ReportInput& in) const {
  if (!in.task || !in.task->pick_task)
    throw std::invalid_argument("path margin figure needs a pick request (plan.yaml pick:)");
  if (!in.optimized && !in.baseline)
    throw std::invalid_argument("path margin figure needs trajectory.csv or baseline.csv");
  const std::string name = "path_margins";
  const planning::TaskConfig& cfg = *in.task->pick_task;
  // One data file per trajectory: t, then each constraint's margin (mm; deg for the angles),
  // '?' where it does not apply.
  auto dump = [&](const TrajectoryData& d, const std::string& file) {
    std::vector<double> t(d.t_s.begin(), d.t_s.end());
    std::vector<Vec3> p;
    for (std::size_t r = 0; r < d.t_s.size(); ++r)
      p.emplace_back(d.p_m[0][r], d.p_m[1][r], d.p_m[2][r]);
    std::vector<std::array<double, planning::kPathConstraintCount>> series;
    planning::check_path(cfg.geometry, cfg.pick, t, p, 0, &series);
    Text s;
    s << "# t_s depart_mm approach_mm floor_mm clearance_mm workspace_mm swing_deg bend_deg from "
      << d.path << "\n";
    for (std::size_t r = 0; r < t.size(); ++r) {
      s << t[r];
      for (int c = 0; c < planning::kPathConstraintCount; ++c) {
        const double v = series[r][static_cast<std::size_t>(c)];
        const double k = c >= 5 ? 180.0 / kPi : 1e3;
        if (std::isfinite(v))
          s << ' ' << v * k;
        else
          s << " ?";
      }
      s << '\n';
    }
    write_file(data_path(file), s.str());
  };
  std::vector<std::pair<std::string, std::string>> runs;  // file, style
  if (in.baseline) {
    dump(*in.baseline, name + "_baseline.dat");
    runs.emplace_back(name + "_baseline.dat", "dt (8,5) lw 1.6");
  }
  if (in.optimized) {
    dump(*in.optimized, name + "_optimized.dat");
    runs.emplace_back(name + "_optimized.dat", "lw 2.2");
  }
  const char* colours[] = {"#0072B2", "#D55E00", "#000000", "#CC79A7", "#009E73", "#E69F00",
                           "#56B4E9"};
  const char* names[] = {"depart", "approach", "floor", "clearance", "workspace", "swing", "bend"};
  const std::string opt_label = optimized_label(in);
  auto panel = [&](Text& b, const std::string& title, const std::string& ylabel,
                   std::initializer_list<int> cols) {
    b << "set title " << q(title) << "\nset ylabel " << q(ylabel) << "\nplot ";
    bool first = true;
    for (const auto& [file, style] : runs)
      for (int c : cols) {
        b << (first ? "" : ", \\\n     ") << q("gnuplot/" + file) << " using 1:" << c + 2
          << " with lines " << style << " lc rgb '" << colours[c] << "' title "
          << q(std::string(names[c]) +
               (file.find("baseline") != std::string::npos ? " (baseline)" : " (" + opt_label + ")"));
        first = false;
      }
    b << ", 0 with lines lw 1 lc rgb '#FF0000' title 'violated below 0'\n";
  };
  Text b;
  b << "set datafile missing '?'\nset xlabel 't [s]'\nset key outside right top vertical\n"
    << "set multiplot layout 3,1\n";
  panel(b, "Vertical corridors: lateral tolerance minus distance to the vertical", "margin [mm]",
        {0, 1});
  panel(b, "Floor and clearance: height above the floor / the clearance line", "margin [mm]", {2, 3});
  panel(b, "Workspace [mm] and passive joints [deg]", "margin [mm | deg]", {4, 5, 6});
  b << "unset multiplot\n";
  return render(name, "Path constraints' margins",
                "Each path constraint's margin against time (the constraint holds where the "
                "margin is >= 0): corridors over the lift and the lower, floor, clearance over the "
                "transfer, workspace reach margin, passive swing and bend; baseline dashed, " +
                    opt_label + " solid.",
                b.str(), options_.height_px * 2);
}

Figure FigureWriter::stop_path(const ReportInput& in) const {
  if (!in.execution || !in.optimized || !in.task)
    throw std::invalid_argument("stop figure needs execution.csv, trajectory.csv and plan.yaml");
  const std::string name = "stop_path";
  const DeltaGeometry g = planning::load_plan_file(in.task->path).task.geometry;
  const ExecutionData& e = *in.execution;
  const TrajectoryData& d = *in.optimized;
  std::vector<Vec3> path;
  for (std::size_t r = 0; r < d.t_s.size(); ++r) path.emplace_back(d.p_m[0][r], d.p_m[1][r], d.p_m[2][r]);
  auto off_path = [&](const Vec3& p) {
    double best = 1e9;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Vec3 a = path[i - 1], v = path[i] - a;
      const double s = v.squaredNorm() > 0 ? std::clamp((p - a).dot(v) / v.squaredNorm(), 0.0, 1.0) : 0.0;
      best = std::min(best, (a + s * v - p).norm());
    }
    return best;
  };
  Text cmd, meas;
  Series sy, sz;
  double worst_cmd = 0, worst_meas = 0, t0 = -1, t1 = 0;
  for (std::size_t r = 0; r < e.t_s.size(); ++r) {
    if (e.phase[r] != "stop") continue;
    const FkResult c = forward_kinematics(g, Vec3(e.q_cmd_rad[0][r], e.q_cmd_rad[1][r], e.q_cmd_rad[2][r]));
    const FkResult m = forward_kinematics(g, Vec3(e.q_rad[0][r], e.q_rad[1][r], e.q_rad[2][r]));
    if (!c.ok() || !m.ok()) continue;
    if (t0 < 0) t0 = e.t_s[r];
    t1 = e.t_s[r];
    cmd << c.point_m[1] << ' ' << c.point_m[2] << '\n';
    meas << m.point_m[1] << ' ' << m.point_m[2] << '\n';
    sy.push_back(c.point_m[1]), sz.push_back(c.point_m[2]);
    sy.push_back(m.point_m[1]), sz.push_back(m.point_m[2]);
    worst_cmd = std::max(worst_cmd, off_path(c.point_m));
    worst_meas = std::max(worst_meas, off_path(m.point_m));
  }
  if (sy.empty()) throw std::invalid_argument("stop figure: execution.csv has no stop rows");
  // The path around the braking segment.
  const double ylo = *std::min_element(sy.begin(), sy.end()), yhi = *std::max_element(sy.begin(), sy.end());
  const double zlo = *std::min_element(sz.begin(), sz.end()), zhi = *std::max_element(sz.begin(), sz.end());
  const double pad = std::max({0.25 * (yhi - ylo), 0.25 * (zhi - zlo), 0.005});
  Text p;
  for (const Vec3& x : path)
    if (x[1] > ylo - 3 * pad && x[1] < yhi + 3 * pad && x[2] > zlo - 3 * pad && x[2] < zhi + 3 * pad)
      p << x[1] << ' ' << x[2] << '\n';
  write_file(data_path(name + "_path.dat"), p.str());
  write_file(data_path(name + "_command.dat"), cmd.str());
  write_file(data_path(name + "_measured.dat"), meas.str());
  Text b;
  b << "set title 'Path-preserving stop: the planned path and the braking trajectory'\n"
    << "set xlabel 'y [m]'\nset ylabel 'z [m]'\n"
    << "set xrange [" << ylo - pad << ":" << yhi + pad << "]\n"
    << "set yrange [" << zlo - pad << ":" << zhi + pad << "]\n"
    << "set key inside top center\n"
    << "plot " << q("gnuplot/" + name + "_path.dat")
    << " using 1:2 with lines lw 6 lc rgb '#BBBBBB' title 'planned path', \\\n     "
    << q("gnuplot/" + name + "_command.dat")
    << " using 1:2 with linespoints lw 1.5 pt 7 ps 0.5 pi 10 lc rgb '#D55E00' title 'braking: commanded', \\\n     "
    << q("gnuplot/" + name + "_measured.dat")
    << " using 1:2 with lines lw 1.5 dt (6,4) lc rgb '#0072B2' title 'braking: measured'\n";
  return render(name, "Path-preserving stop",
                "A stop at t = " + num(t0) + " s: the rest of the path is re-timed within the joint "
                "limits, so the tool brakes along the planned path (grey) and is at rest " +
                    num(t1 - t0) + " s later. Commanded positions (FK of the setpoints) stay within " +
                    num(worst_cmd * 1e3) + " mm of the path, measured ones within " +
                    num(worst_meas * 1e3) + " mm (servo lag).",
                b.str(), options_.height_px);
}

Figure FigureWriter::plan_convergence(const ConvergenceData& c,
                                      const std::string& algorithm) const {
  const std::string name = "convergence";
  Text t;
  t << "# iteration evaluations best mean feasible_fraction from " << c.path << "\n";
  for (std::size_t r = 0; r < c.iteration.size(); ++r)
    t << c.iteration[r] << ' ' << c.evaluations[r] << ' ' << c.best[r] << ' ' << c.mean[r] << ' '
      << c.feasible_fraction[r] << '\n';
  write_file(data_path(name + ".dat"), t.str());
  std::string alg = algorithm.empty() ? "the optimizer" : algorithm;
  for (auto& ch : alg) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  Text b;
  b << "set title " << q("Convergence of " + alg) << "\n"
    << "set xlabel 'iteration'\nset ylabel 'best objective f (dimensionless)'\n"
    << "set y2label 'feasible share of the population'\nset y2range [0:1.25]\nset y2tics 0, 0.2, "
       "1\nset ytics nomirror\n"
    << "set key inside top center horizontal reverse Left opaque\n"
    << "set offsets 0, 0, graph 0.16, 0\n"
    << "plot " << q("gnuplot/" + name + ".dat")
    << " using 1:3 with linespoints lw 2.2 pt 7 ps 0.5 lc rgb '#0072B2' title 'best so far', \\\n"
    << "     " << q("gnuplot/" + name + ".dat")
    << " using 1:5 axes x1y2 with lines lw 1.4 dt (6,4) lc rgb '#009E73' title 'feasible share "
       "(right axis)'\n";
  return render(
      name, "Convergence",
      "Best objective per iteration of " + alg + " and the share of feasible members (right axis).",
      b.str(), options_.height_px);
}

namespace {

/// Grid of small panels for several problems of a study.
struct Grid {
  int cols = 1, rows = 1, width = 0, height = 0;
};
Grid grid_for(std::size_t n, const FigureOptions& o) {
  Grid g;
  g.cols = n <= 1 ? 1 : n <= 4 ? 2 : n <= 9 ? 3 : 4;
  g.rows = static_cast<int>((n + static_cast<std::size_t>(g.cols) - 1) /
                            static_cast<std::size_t>(g.cols));
  if (n <= 1) {
    g.width = o.width_px;
    g.height = o.height_px;
  } else {
    g.width = std::min(4000, o.width_px * (g.cols >= 3 ? 16 : 12) / 10);
    g.height = std::min(4000, g.rows * std::max(240, o.height_px * 11 / 20) + 40);
  }
  return g;
}

/// Log scale for values spanning more than three decades, all positive.
bool wants_log(const std::vector<const Series*>& all) {
  double lo = INFINITY, hi = 0;
  for (const Series* s : all)
    for (double v : *s) {
      if (std::isnan(v)) continue;
      if (v <= 0) return false;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return hi > 0 && lo < INFINITY && hi / lo > 1e3;
}

std::size_t index_of(const StudyData& s, const std::string& contender) {
  const auto it = std::find(s.contenders.begin(), s.contenders.end(), contender);
  return static_cast<std::size_t>(it - s.contenders.begin());
}
std::string colour_of(const StudyData& s, const std::string& contender) {
  return kPalette[index_of(s, contender) % kPaletteSize];
}
/// Past the palette's 8 colours, contenders differ by dash type and point type too.
std::string dash_of(const StudyData& s, const std::string& contender) {
  static const char* const dashes[] = {"1", "(8,4)", "(2,3)", "(10,3,2,3)"};
  return dashes[(index_of(s, contender) / kPaletteSize) % 4];
}
int point_of(const StudyData& s, const std::string& contender) {
  static const int points[] = {7, 5, 9, 13};
  return points[(index_of(s, contender) / kPaletteSize) % 4];
}

}  // namespace

std::string enhanced_text(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '^' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}' ||
        c == '\\')
      out += '\\';
    out += c;
  }
  return out;
}

Figure FigureWriter::study_convergence(const StudyData& s) const {
  const std::string name = "study_convergence";
  std::vector<const StudyProblem*> shown;
  for (const auto& p : s.problems)
    if (std::any_of(p.cells.begin(), p.cells.end(),
                    [](const StudyCell& c) { return !c.row.empty(); }))
      shown.push_back(&p);
  if (shown.empty())
    throw std::invalid_argument("study has no convergence curves (" + s.curves_path + ")");
  const Grid g = grid_for(shown.size(), options_);
  Text t, b;
  std::size_t block = 0;
  std::set<std::string> titled;  // each algorithm named in the first panel it appears in
  if (shown.size() > 1)
    b << "set multiplot layout " << g.rows << "," << g.cols
      << " title 'Convergence: median over runs of the best objective so far' font ',13'\n";
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const StudyProblem& p = *shown[i];
    std::vector<std::string> plots;
    std::vector<const Series*> all;
    bool any_title = false;
    for (const auto& c : p.cells) {
      if (c.row.empty()) continue;
      t << "# " << p.name << " / " << c.contender
        << ": row mean_evaluations mean_best median_best\n";
      for (std::size_t r = 0; r < c.row.size(); ++r)
        t << c.row[r] << ' ' << c.mean_evaluations[r] << ' ' << c.mean_best[r] << ' '
          << c.median_best[r] << '\n';
      t << "\n\n";
      std::string label = c.contender;
      for (auto& ch : label) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      plots.push_back(q("gnuplot/" + name + ".dat") + " index " + std::to_string(block) +
                      " using 1:4 with lines lw " + (shown.size() > 1 ? "1.6" : "2.2") + " dt " +
                      dash_of(s, c.contender) + " lc rgb " + q(colour_of(s, c.contender)) +
                      (titled.insert(c.contender).second
                           ? (any_title = true, " title " + q(enhanced_text(label)))
                           : std::string(" notitle")));
      all.push_back(&c.median_best);
      ++block;
    }
    b << "set title "
      << q(shown.size() > 1 ? enhanced_text(p.name)
                            : "Convergence on " + enhanced_text(p.name) +
                                  ": median over runs of the best objective so far")
      << "\n"
      << "set xlabel 'iteration'\nset ylabel 'best objective'\n"
      << (wants_log(all) ? "set logscale y\nset format y '10^{%T}'\n"
                         : "unset logscale y\nset format y '% g'\n")
      << (!any_title         ? "unset key\n"
          : shown.size() > 1 ? "set key top right font ',9' samplen 2\n"
                             : "set key outside right top vertical\n")
      << "plot ";
    for (std::size_t k = 0; k < plots.size(); ++k) b << (k ? ", \\\n     " : "") << plots[k];
    b << "\n";
  }
  if (shown.size() > 1) b << "unset multiplot\n";
  write_file(data_path(name + ".dat"), t.str());
  Figure f = render(
      name, "Convergence of every algorithm",
      "Median over runs of the best objective so far against the iteration, one curve per "
      "algorithm" +
          std::string(shown.size() > 1 ? ", one panel per problem (each algorithm named in the "
                                         "first panel it appears in)"
                                       : "") +
          "; log scale where the values span more than three decades (cf. the paper's Fig. 8).",
      b.str(), g.height, g.width);
  return f;
}

Figure FigureWriter::study_boxplot(const StudyData& s) const {
  const std::string name = "study_objective_boxplot";
  std::vector<const StudyProblem*> shown;
  for (const auto& p : s.problems)
    if (std::any_of(p.cells.begin(), p.cells.end(),
                    [](const StudyCell& c) { return !c.runs_value.empty(); }))
      shown.push_back(&p);
  if (shown.empty()) throw std::invalid_argument("study has no run values (" + s.runs_path + ")");
  const Grid g = grid_for(shown.size(), options_);
  Text t, b;
  std::size_t block = 0;
  if (shown.size() > 1)
    b << "set multiplot layout " << g.rows << "," << g.cols
      << " title 'Best objective of each run, per algorithm (box: quartiles, whiskers: 1.5 IQR)' "
         "font ',13'\n";
  b << "set style data boxplot\nset style boxplot outliers pointtype 7 fraction 0.95\n"
    << "set style fill solid 0.35 border lc rgb '#222222'\nset boxwidth 0.5\nset pointsize 0.5\n"
    << "set offsets 0, 0, graph 0.06, graph 0.06\nunset key\n";
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const StudyProblem& p = *shown[i];
    Text tics;
    std::vector<std::string> plots;
    std::vector<const Series*> all;
    int x = 0;
    for (const auto& c : p.cells) {
      if (c.runs_value.empty()) continue;
      t << "# " << p.name << " / " << c.contender << ": best objective of each run\n";
      for (double v : c.runs_value) t << v << '\n';
      t << "\n\n";
      ++x;
      std::string label = c.contender;
      for (auto& ch : label) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      tics << (x > 1 ? ", " : "")
           << q(enhanced_text(label) +
                (shown.size() > 1 ? "" : " (" + std::to_string(c.runs_value.size()) + ")"))
           << ' ' << x;
      plots.push_back(q("gnuplot/" + name + ".dat") + " index " + std::to_string(block) +
                      " using (" + std::to_string(x) + "):1 lc rgb " +
                      q(colour_of(s, c.contender)));
      all.push_back(&c.runs_value);
      ++block;
    }
    b << "set title "
      << q(shown.size() > 1 ? enhanced_text(p.name)
                            : "Best objective of each run on " + enhanced_text(p.name) +
                                  " (box: quartiles, whiskers: 1.5 IQR)")
      << "\n"
      << "set xtics (" << tics.str() << ") scale 0"
      << (x > 4 && (shown.size() > 1 || x > 8) ? " rotate by 30 right" : "") << "\n"
      << "set xrange [0.4:" << x + 0.6 << "]\n"
      << "set xlabel " << q(shown.size() > 1 ? "" : "algorithm (runs)")
      << "\nset ylabel 'best objective'\n"
      << (wants_log(all) ? "set logscale y\nset format y '10^{%T}'\n"
                         : "unset logscale y\nset format y '% g'\n")
      << "plot ";
    for (std::size_t k = 0; k < plots.size(); ++k) b << (k ? ", \\\n     " : "") << plots[k];
    b << "\n";
  }
  if (shown.size() > 1) b << "unset multiplot\n";
  write_file(data_path(name + ".dat"), t.str());
  return render(name, "Objective per algorithm",
                "Distribution over runs of the best objective per algorithm" +
                    std::string(shown.size() > 1 ? ", one panel per problem" : "") +
                    " (cf. the paper's Fig. 6).",
                b.str(), g.height, g.width);
}

Figure FigureWriter::study_trajectory(const StudyData& s) const {
  if (s.trajectory_runs.empty())
    throw std::invalid_argument("study has no trajectory runs (" + s.trajectory_path + ")");
  const std::string name = "study_trajectory";
  Text t, b;
  std::vector<std::string> plots;
  std::size_t block = 0;
  Series k1, k2;
  for (const auto& c : s.contenders) {
    std::size_t n = 0;
    for (const auto& r : s.trajectory_runs)
      if (r.contender == c) {
        t << r.kappa1_s << ' ' << r.kappa2_deg_s3 << ' ' << (r.feasible_dense ? 1 : 0) << '\n';
        k1.push_back(r.kappa1_s);
        k2.push_back(r.kappa2_deg_s3);
        ++n;
      }
    if (n == 0) continue;
    t << "\n\n";
    std::string label = c;
    for (auto& ch : label) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    const std::string file = q("gnuplot/" + name + ".dat") + " index " + std::to_string(block);
    const std::string style =
        " pt " + std::to_string(point_of(s, c)) + " ps 1.1 lc rgb " + q(colour_of(s, c));
    // dense-feasible answers filled, others open (point type + 1 is the open variant)
    plots.push_back(file + " using 1:($3 == 1 ? $2 : NaN) with points" + style + " title " +
                    q(enhanced_text(label)));
    plots.push_back(file + " using 1:($3 == 1 ? NaN : $2) with points pt " +
                    std::to_string(point_of(s, c) - 1) + " ps 1.1 lc rgb " + q(colour_of(s, c)) +
                    " notitle");
    ++block;
  }
  t << "# baseline\n" << s.baseline_kappa1_s << ' ' << s.baseline_kappa2_deg_s3 << '\n';
  write_file(data_path(name + ".dat"), t.str());
  plots.push_back(q("gnuplot/" + name + ".dat") + " index " + std::to_string(block) +
                  " using 1:2 with points pt 3 ps 2.5 lw 2 lc rgb '#000000' title " +
                  q("baseline (" + (Text() << std::setprecision(4) << s.baseline_kappa1_s).str() +
                    " s, " + (Text() << std::setprecision(5) << s.baseline_kappa2_deg_s3).str() +
                    " deg/s^3)"));
  const bool log_k2 =
      wants_log({&k2}) ||
      (s.baseline_kappa2_deg_s3 > 0 && !k2.empty() && *std::min_element(k2.begin(), k2.end()) > 0 &&
       s.baseline_kappa2_deg_s3 / *std::min_element(k2.begin(), k2.end()) > 20);
  b << "set title 'Each run of the trajectory study: duration against jerk (filled: passes the "
       "dense check)'\n"
    << "set xlabel 'duration κ1 [s]'\nset ylabel 'κ2 = Σ RMS jerk [deg/s^3]'\n"
    << (log_k2 ? "set logscale y\n" : "")
    << "set key outside right top vertical font ',9'\nset offsets graph 0.03, graph 0.03, graph "
       "0.05, graph 0.05\n"
    << "plot ";
  for (std::size_t k = 0; k < plots.size(); ++k) b << (k ? ", \\\n     " : "") << plots[k];
  b << "\n";
  return render(
      name, "Trajectory study: κ1 against κ2",
      "Duration and Σ RMS jerk of each run's answer, per algorithm, against the baseline (the "
      "paper's Tables 7 and 8, run by run); open markers fail the dense verification.",
      b.str(), options_.height_px);
}

Figure FigureWriter::pareto_front(const std::string& path) const {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);  // header
  Text all, chosen;
  int rows = 0;
  std::string chosen_label;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string w; std::getline(ss, w, ',');) c.push_back(w);
    if (c.size() < 5) throw std::runtime_error(path + ": malformed row '" + line + "'");
    char* e1 = nullptr;
    char* e2 = nullptr;
    const double t = std::strtod(c[1].c_str(), &e1);
    const double k2 = std::strtod(c[2].c_str(), &e2);
    if (*e1 || *e2 || !std::isfinite(t) || !std::isfinite(k2))
      throw std::runtime_error(path + ": malformed row '" + line + "'");
    all << t << ' ' << k2 << '\n';
    if (c[4] == "1") {
      chosen << t << ' ' << k2 << '\n';
      chosen_label = (Text() << std::setprecision(4) << t).str() + " s, " +
                     (Text() << std::setprecision(5) << k2).str() + " deg/s^3";
    }
    ++rows;
  }
  if (rows == 0) throw std::runtime_error(path + ": no points");
  const std::string name = "pareto_front";
  write_file(data_path(name + ".dat"), all.str() + "\n\n" + chosen.str());
  Text b;
  b << "set title 'Time-jerk Pareto front (each point dense-verified)'\n"
    << "set xlabel 'duration κ1 [s]'\nset ylabel 'κ2 = Σ RMS jerk [deg/s^3]'\nset logscale y\n"
    << "set key top right\nset offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n"
    << "plot " << q("gnuplot/" + name + ".dat")
    << " index 0 using 1:2 with linespoints pt 7 ps 1.2 lc rgb '#1f77b4' title 'front', \\\n     "
    << q("gnuplot/" + name + ".dat") << " index 1 using 1:2 with points pt 6 ps 3 lw 2.5 lc rgb "
    << "'#d62728' title " << q(enhanced_text("chosen (" + chosen_label + ")")) << "\n";
  return render(name, "Time-jerk Pareto front",
                "The non-dominated plans of one request (deltactl plan --pareto N): duration "
                "against Σ RMS jerk, each verified densely; the circled point is the plan chosen "
                "by the configured objective.",
                b.str(), options_.height_px);
}

namespace {
const std::vector<std::string>& pick_columns() {
  static const std::vector<std::string> c{
      "object_id", "seen_s", "outcome",          "start_s",        "touch_s",
      "depart_s",  "end_s",  "tracking_samples", "tracking_p50_m", "tracking_max_m"};
  return c;
}
}  // namespace

Figure FigureWriter::pick_timeline(const std::string& path) const {
  const CsvTable t = CsvTable::read(path, pick_columns(), true);
  const auto id = t.numbers("object_id"), seen = t.numbers("seen_s"), start = t.numbers("start_s"),
             touch = t.numbers("touch_s"), depart = t.numbers("depart_s"), end = t.numbers("end_s");
  const auto outcome = t.text("outcome");
  Text picked, lost, seen_pts;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    seen_pts << seen[r] << ' ' << id[r] << '\n';
    if (outcome[r] == "picked")
      picked << start[r] << ' ' << id[r] << ' ' << touch[r] << ' ' << depart[r] << ' ' << end[r]
             << '\n';
    else
      lost << seen[r] << ' ' << id[r] << '\n';
  }
  const std::string name = "pick_timeline";
  const std::string dat = "gnuplot/" + name + ".dat";
  write_file(data_path(name + ".dat"),
             seen_pts.str() + "\n\n" +
                 (picked.str().empty() ? "nan nan nan nan nan\n" : picked.str()) + "\n\n" +
                 (lost.str().empty() ? "nan nan\n" : lost.str()));
  Text b;
  b << "set title 'Pick stream: each object from its sighting to its place'\n"
    << "set xlabel 'time from the stream start [s]'\nset ylabel 'object id'\nset key outside "
       "below\n"
    << "plot " << q(dat)
    << " index 0 using 1:2 with points pt 7 ps 0.5 lc rgb '#7f7f7f' title 'seen by the belt', \\\n"
    << "  " << q(dat)
    << " index 1 using 1:2:($3-$1):(0) with vectors nohead lw 3 lc rgb '#1f77b4' title 'approach', "
       "\\\n"
    << "  " << q(dat)
    << " index 1 using 3:2:($4-$3):(0) with vectors nohead lw 5 lc rgb '#2ca02c' title 'dwell on "
       "the object', \\\n"
    << "  " << q(dat)
    << " index 1 using 4:2:($5-$4):(0) with vectors nohead lw 3 lc rgb '#ff7f0e' title 'lift and "
       "place', \\\n"
    << "  " << q(dat)
    << " index 2 using 1:2 with points pt 2 ps 1.5 lw 2 lc rgb '#d62728' title 'missed, too late "
       "or failed'\n";
  return render(name, "Pick stream timeline",
                "Every object the belt reported (grey), and for each one picked its approach, "
                "the dwell on the moving object and the lift to the place; the picks run back to "
                "back. Red crosses: objects missed (out of reach before the robot was free), too "
                "late (the plan came after it had to start) or whose execution failed.",
                b.str(), options_.height_px);
}

Figure FigureWriter::pick_tracking(const std::string& path, double target_m) const {
  const CsvTable t = CsvTable::read(path, pick_columns(), true);
  const auto id = t.numbers("object_id"), n = t.numbers("tracking_samples"),
             p50 = t.numbers("tracking_p50_m"), mx = t.numbers("tracking_max_m");
  Text d;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (n[r] > 0) d << id[r] << ' ' << p50[r] * 1e3 << ' ' << mx[r] * 1e3 << '\n';
  const std::string name = "pick_tracking";
  const std::string body = d.str().empty() ? "nan nan nan\n" : d.str();
  write_file(data_path(name + ".dat"), body);
  Text b;
  b << "set title 'Tracking error during each pick window'\n"
    << "set xlabel 'object id'\nset ylabel '|tool - object| [mm]'\nset yrange [0:*]\n"
    << "set key top left\n"
    << "plot " << q("gnuplot/" + name + ".dat")
    << " using 1:3 with impulses lw 2 lc rgb '#ff7f0e' title 'largest', \\\n"
    << "  " << q("gnuplot/" + name + ".dat")
    << " using 1:2 with points pt 7 ps 0.8 lc rgb '#1f77b4' title 'median', \\\n"
    << "  " << target_m * 1e3 << " with lines dt 2 lw 2 lc rgb '#d62728' title "
    << q(enhanced_text((Text() << std::setprecision(3) << target_m * 1e3).str() + " mm target"))
    << "\n";
  return render(name, "Tracking error",
                "For every pick, the median and the largest distance between the tool (forward "
                "kinematics of the simulated robot's measured joints) and the moving object "
                "during its pick window (touch to the end of the dwell), against the target.",
                b.str(), options_.height_px);
}
Figure FigureWriter::study_ranks(const StudyData& s) const {
  const std::string name = "study_ranks";
  // Rank of each contender on each problem by its mean value (1 = best, ties share the mean rank):
  // the numbers behind the Friedman mean ranks.
  std::vector<Series> ranks(s.contenders.size());
  std::size_t problems = 0;
  for (const auto& p : s.problems) {
    std::vector<std::pair<double, std::size_t>> means;
    for (std::size_t k = 0; k < s.contenders.size(); ++k) {
      const StudyCell* c = s.cell(p.name, s.contenders[k]);
      if (!c || c->runs_value.empty()) continue;
      double sum = 0;
      for (double v : c->runs_value) sum += v;
      means.emplace_back(sum / static_cast<double>(c->runs_value.size()), k);
    }
    if (means.size() < 2) continue;
    ++problems;
    std::sort(means.begin(), means.end());
    for (std::size_t a = 0; a < means.size();) {
      std::size_t e = a;
      while (e + 1 < means.size() && means[e + 1].first == means[a].first) ++e;
      const double rank = 0.5 * static_cast<double>(a + e) + 1.0;
      for (std::size_t m = a; m <= e; ++m) ranks[means[m].second].push_back(rank);
      a = e + 1;
    }
  }
  if (problems < 2)
    throw std::invalid_argument("rank figure needs at least two problems with two contenders");
  Text t, tics, b;
  std::vector<std::string> plots;
  int x = 0;
  std::size_t block = 0;
  for (std::size_t k = 0; k < s.contenders.size(); ++k) {
    if (ranks[k].empty()) continue;
    t << "# " << s.contenders[k] << ": rank on each problem\n";
    for (double r : ranks[k]) t << r << '\n';
    t << "\n\n";
    ++x;
    std::string label = s.contenders[k];
    for (auto& ch : label) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    double mean = 0;
    for (double r : ranks[k]) mean += r;
    mean /= static_cast<double>(ranks[k].size());
    tics << (x > 1 ? ", " : "")
         << q(enhanced_text(label) + " (" + (Text() << std::setprecision(3) << mean).str() + ")")
         << ' ' << x;
    plots.push_back(q("gnuplot/" + name + ".dat") + " index " + std::to_string(block) + " using (" +
                    std::to_string(x) + "):1 lc rgb " + q(kPalette[k % kPaletteSize]));
    ++block;
  }
  write_file(data_path(name + ".dat"), t.str());
  b << "set title "
    << q("Rank of each algorithm on each of the " + std::to_string(problems) +
         " problems (1 = best mean)")
    << "\n"
    << "set xlabel 'algorithm (mean rank)'\nset ylabel 'rank on a problem'\n"
    << "set style data boxplot\nset style boxplot outliers pointtype 7 fraction 0.95\n"
    << "set style fill solid 0.35 border lc rgb '#222222'\nset boxwidth 0.5\nset pointsize 0.6\n"
    << "set xtics (" << tics.str() << ") scale 0\nset xrange [0.4:" << x + 0.6 << "]\n"
    << "set yrange [0.5:" << static_cast<double>(s.contenders.size()) + 0.5
    << "]\nset ytics 1\nunset key\nplot ";
  for (std::size_t k = 0; k < plots.size(); ++k) b << (k ? ", \\\n     " : "") << plots[k];
  b << "\n";
  return render(
      name, "Ranks per algorithm",
      "Distribution over the problems of each algorithm's rank by its mean best objective (the "
      "numbers behind the Friedman mean ranks; cf. the paper's Fig. 6).",
      b.str(), options_.height_px);
}

Figure FigureWriter::vibration(const ReportInput& in) const {
  std::vector<std::pair<std::string, const ExecutionData*>> panels;
  if (in.baseline_execution) panels.emplace_back("baseline", &*in.baseline_execution);
  if (in.execution)
    panels.emplace_back(in.baseline_execution ? optimized_label(in) : "execution", &*in.execution);
  if (panels.empty())
    throw std::invalid_argument("vibration figure needs execution.csv or baseline_execution.csv");
  const std::string name = "vibration";
  std::vector<const Series*> all;
  double t_max = 0;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const ExecutionData& e = *panels[p].second;
    Text t;
    t << "# t_s vib_x vib_y vib_z [m/s^2] from " << e.path << "\n";
    for (std::size_t r = 0; r < e.t_s.size(); ++r)
      t << e.t_s[r] << ' ' << e.vib_m_s2[0][r] << ' ' << e.vib_m_s2[1][r] << ' ' << e.vib_m_s2[2][r]
        << '\n';
    write_file(data_path(name + "_" + std::to_string(p) + ".dat"), t.str());
    for (const auto& s : e.vib_m_s2) all.push_back(&s);
    t_max = std::max(t_max, e.t_s.back());
  }
  const auto range = span(all, 1e-6);
  const int height = panels.size() > 1 ? options_.height_px * 4 / 3 : options_.height_px;
  Text b;
  if (panels.size() > 1)
    b << "set multiplot layout " << panels.size()
      << ",1 title 'Platform vibration acceleration (same scales)' font ',13'\n";
  const char* axis_name[3] = {"x", "y", "z"};
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const ExecutionData& e = *panels[p].second;
    b << "set title " << q(panels[p].first + ": vibration acceleration of the platform") << "\n"
      << "set xlabel 'time t [s]'\nset ylabel 'vibration acceleration [m/s^2]'\n"
      << "set xrange [0:" << t_max << "]\nset yrange [" << range.first << ":" << range.second
      << "]\n"
      << "set key inside top left horizontal reverse Left opaque\nunset arrow\nunset label\n";
    if (e.settle_begin < e.t_s.size()) {
      const double te = e.t_s[e.settle_begin];
      b << "set arrow from " << te << ", graph 0 to " << te
        << ", graph 1 nohead lw 1.4 dt (4,4) lc rgb '#555555'\n";
      // The label reads away from the line, toward the side with room for it.
      const bool left = te > 0.7 * t_max;
      b << "set label "
        << q(left ? "end of motion, then " + e.phase[e.settle_begin] + " → "
                  : " ← end of motion, then " + e.phase[e.settle_begin])
        << " at " << te << ", graph 0.07 " << (left ? "right" : "left") << " font ',10'\n";
    }
    b << "plot ";
    for (int a = 0; a < 3; ++a)
      b << (a ? ", " : "") << q("gnuplot/" + name + "_" + std::to_string(p) + ".dat")
        << " using 1:" << a + 2 << " with lines lw 1.5 lc rgb " << q(kJointColour[a]) << " title "
        << q(axis_name[a]);
    b << "\n";
  }
  if (panels.size() > 1) b << "unset multiplot\n";
  return render(
      name, "Platform vibration",
      "Vibration acceleration of the moving platform [m/s^2] against time" +
          std::string(panels.size() > 1 ? ", baseline above, optimized below, on the same scales"
                                        : "") +
          "; the dashed line marks the end of the motion (cf. the paper's Figs. 14 and 15).",
      b.str(), height);
}

}  // namespace delta::report
