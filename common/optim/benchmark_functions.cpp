#include "optim/benchmark_functions.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "math/errors.hpp"

namespace delta::optim {
namespace {

constexpr double kPi = std::numbers::pi;

// Shekel's foxholes (F14): a_1j cycles through -32..32, a_2j steps through the same values.
double foxholes_a(int row, int j) {
  static constexpr double v[5] = {-32.0, -16.0, 0.0, 16.0, 32.0};
  return row == 0 ? v[j % 5] : v[j / 5];
}

// Kowalik (F15).
constexpr double kKowalikA[11] = {0.1957, 0.1947, 0.1735, 0.1600, 0.0844, 0.0627,
                                  0.0456, 0.0342, 0.0323, 0.0235, 0.0246};
constexpr double kKowalikInvB[11] = {0.25, 0.5, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0};

// Hartmann 3 (F19) and 6 (F20).
constexpr double kHartC[4] = {1.0, 1.2, 3.0, 3.2};
constexpr double kHart3A[4][3] = {{3, 10, 30}, {0.1, 10, 35}, {3, 10, 30}, {0.1, 10, 35}};
constexpr double kHart3P[4][3] = {{0.3689, 0.1170, 0.2673},
                                  {0.4699, 0.4387, 0.7470},
                                  {0.1091, 0.8732, 0.5547},
                                  {0.03815, 0.5743, 0.8828}};
constexpr double kHart6A[4][6] = {{10, 3, 17, 3.5, 1.7, 8},
                                  {0.05, 10, 17, 0.1, 8, 14},
                                  {3, 3.5, 1.7, 10, 17, 8},
                                  {17, 8, 0.05, 10, 0.1, 14}};
constexpr double kHart6P[4][6] = {{0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886},
                                  {0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991},
                                  {0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650},
                                  {0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381}};

// Shekel (F21-F23).
constexpr double kShekelA[10][4] = {{4, 4, 4, 4}, {1, 1, 1, 1}, {8, 8, 8, 8}, {6, 6, 6, 6},
                                    {3, 7, 3, 7}, {2, 9, 2, 9}, {5, 5, 3, 3}, {8, 1, 8, 1},
                                    {6, 2, 6, 2}, {7, 3.6, 7, 3.6}};
constexpr double kShekelC[10] = {0.1, 0.2, 0.2, 0.4, 0.4, 0.6, 0.3, 0.7, 0.5, 0.5};

/// Penalty u(x, a, k, m) of F12/F13.
double u_pen(double x, double a, double k, double m) {
  if (x > a) return k * std::pow(x - a, m);
  if (x < -a) return k * std::pow(-x - a, m);
  return 0.0;
}

double shekel(const Eigen::VectorXd& x, int m) {
  double s = 0.0;
  for (int i = 0; i < m; ++i) {
    double q = kShekelC[i];
    for (int j = 0; j < 4; ++j) q += (x[j] - kShekelA[i][j]) * (x[j] - kShekelA[i][j]);
    s -= 1.0 / q;
  }
  return s;
}

/// F7's noise in [0, 1): a hash of (seed, the bits of x), so that it is reproducible, the same
/// for the same point whatever the evaluation order, and safe to compute from several threads.
double noise(const Eigen::VectorXd& x, std::uint64_t seed) {
  std::uint64_t h = seed ^ 0x9E3779B97F4A7C15ULL;
  auto mix = [](std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    std::uint64_t bits = 0;
    const double v = x[i] == 0.0 ? 0.0 : x[i];  // -0 and +0 give the same noise
    std::memcpy(&bits, &v, sizeof bits);
    h = mix(h + bits + 0x9E3779B97F4A7C15ULL);
  }
  return static_cast<double>(mix(h) >> 11) * 0x1.0p-53;
}

struct Spec {
  int dim;        // table dimension
  double lo, hi;  // range (F17 overrides per dimension)
  bool scalable;  // F1-F13
};

Spec spec_of(int id) {
  switch (id) {
    case 1: return {30, -100, 100, true};
    case 2: return {30, -10, 10, true};
    case 3: return {30, -100, 100, true};
    case 4: return {30, -100, 100, true};
    case 5: return {30, -30, 30, true};
    case 6: return {30, -100, 100, true};
    case 7: return {30, -1.28, 1.28, true};
    case 8: return {30, -500, 500, true};
    case 9: return {30, -5.12, 5.12, true};
    case 10: return {30, -32, 32, true};
    case 11: return {30, -600, 600, true};
    case 12: return {30, -50, 50, true};
    case 13: return {30, -50, 50, true};
    case 14: return {2, -65.536, 65.536, false};
    case 15: return {4, -5, 5, false};
    case 16: return {2, -5, 5, false};
    case 17: return {2, -5, 15, false};
    case 18: return {2, -2, 2, false};
    case 19: return {3, 0, 1, false};
    case 20: return {6, 0, 1, false};
    default: return {4, 0, 10, false};  // 21-23
  }
}

/// F1-F7, the unimodal functions (noise_seed: F7's noise).
double unimodal(int id, const Eigen::VectorXd& x, std::uint64_t noise_seed) {
  const Eigen::Index n = x.size();
  switch (id) {
    case 1:
      return x.squaredNorm();
    case 2: {
      double s = 0.0, p = 1.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        s += std::abs(x[i]);
        p *= std::abs(x[i]);
      }
      return s + p;
    }
    case 3: {
      double s = 0.0, partial = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        partial += x[i];
        s += partial * partial;
      }
      return s;
    }
    case 4:
      return x.cwiseAbs().maxCoeff();
    case 5: {
      double s = 0.0;
      for (Eigen::Index i = 0; i + 1 < n; ++i) {
        const double a = x[i + 1] - x[i] * x[i];
        s += 100.0 * a * a + (x[i] - 1.0) * (x[i] - 1.0);
      }
      return s;
    }
    case 6:
      return (x.array() + 0.5).square().sum();
    case 7: {
      double s = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) s += static_cast<double>(i + 1) * std::pow(x[i], 4);
      return s + noise(x, noise_seed);
    }
  }
  throw std::logic_error("unimodal: no F" + std::to_string(id));
}

/// F8-F13, the multimodal functions of scalable dimension.
double multimodal(int id, const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  const auto nd = static_cast<double>(n);
  switch (id) {
    case 8: {
      double s = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) s -= x[i] * std::sin(std::sqrt(std::abs(x[i])));
      return s;
    }
    case 9: {
      double s = 0.0;
      for (Eigen::Index i = 0; i < n; ++i)
        s += x[i] * x[i] - 10.0 * std::cos(2.0 * kPi * x[i]) + 10.0;
      return s;
    }
    case 10: {
      double sq = 0.0, cs = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        sq += x[i] * x[i];
        cs += std::cos(2.0 * kPi * x[i]);
      }
      return -20.0 * std::exp(-0.2 * std::sqrt(sq / nd)) - std::exp(cs / nd) + 20.0 +
             std::numbers::e;
    }
    case 11: {
      double s = 0.0, p = 1.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        s += x[i] * x[i];
        p *= std::cos(x[i] / std::sqrt(static_cast<double>(i + 1)));
      }
      return s / 4000.0 - p + 1.0;
    }
    case 12: {
      Eigen::VectorXd y = 1.0 + (x.array() + 1.0) / 4.0;
      double s = 10.0 * std::pow(std::sin(kPi * y[0]), 2);
      for (Eigen::Index i = 0; i + 1 < n; ++i)
        s += (y[i] - 1.0) * (y[i] - 1.0) * (1.0 + 10.0 * std::pow(std::sin(kPi * y[i + 1]), 2));
      s += (y[n - 1] - 1.0) * (y[n - 1] - 1.0);
      double pen = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) pen += u_pen(x[i], 10.0, 100.0, 4.0);
      return kPi / nd * s + pen;
    }
    case 13: {
      double s = std::pow(std::sin(3.0 * kPi * x[0]), 2);
      for (Eigen::Index i = 0; i + 1 < n; ++i)
        s += (x[i] - 1.0) * (x[i] - 1.0) * (1.0 + std::pow(std::sin(3.0 * kPi * x[i + 1]), 2));
      s +=
          (x[n - 1] - 1.0) * (x[n - 1] - 1.0) * (1.0 + std::pow(std::sin(2.0 * kPi * x[n - 1]), 2));
      double pen = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) pen += u_pen(x[i], 5.0, 100.0, 4.0);
      return 0.1 * s + pen;
    }
  }
  throw std::logic_error("multimodal: no F" + std::to_string(id));
}

/// F14-F23, the multimodal functions of fixed dimension.
double fixed_dimension(int id, const Eigen::VectorXd& x) {
  switch (id) {
    case 14: {
      double s = 1.0 / 500.0;
      for (int j = 0; j < 25; ++j) {
        const double d0 = x[0] - foxholes_a(0, j);
        const double d1 = x[1] - foxholes_a(1, j);
        s += 1.0 / (static_cast<double>(j + 1) + std::pow(d0, 6) + std::pow(d1, 6));
      }
      return 1.0 / s;
    }
    case 15: {
      double s = 0.0;
      for (int i = 0; i < 11; ++i) {
        const double b = 1.0 / kKowalikInvB[i];
        const double r = kKowalikA[i] - x[0] * (b * b + b * x[1]) / (b * b + b * x[2] + x[3]);
        s += r * r;
      }
      return s;
    }
    case 16: {
      const double a = x[0], b = x[1];
      return 4.0 * a * a - 2.1 * std::pow(a, 4) + std::pow(a, 6) / 3.0 + a * b - 4.0 * b * b +
             4.0 * std::pow(b, 4);
    }
    case 17: {
      const double a = x[0], b = x[1];
      const double q = b - 5.1 / (4.0 * kPi * kPi) * a * a + 5.0 / kPi * a - 6.0;
      return q * q + 10.0 * (1.0 - 1.0 / (8.0 * kPi)) * std::cos(a) + 10.0;
    }
    case 18: {
      const double a = x[0], b = x[1];
      const double t1 =
          1.0 + (a + b + 1.0) * (a + b + 1.0) *
                    (19.0 - 14.0 * a + 3.0 * a * a - 14.0 * b + 6.0 * a * b + 3.0 * b * b);
      const double t2 =
          30.0 + (2.0 * a - 3.0 * b) * (2.0 * a - 3.0 * b) *
                     (18.0 - 32.0 * a + 12.0 * a * a + 48.0 * b - 36.0 * a * b + 27.0 * b * b);
      return t1 * t2;
    }
    case 19: {
      double s = 0.0;
      for (int i = 0; i < 4; ++i) {
        double e = 0.0;
        for (int j = 0; j < 3; ++j) e += kHart3A[i][j] * std::pow(x[j] - kHart3P[i][j], 2);
        s -= kHartC[i] * std::exp(-e);
      }
      return s;
    }
    case 20: {
      double s = 0.0;
      for (int i = 0; i < 4; ++i) {
        double e = 0.0;
        for (int j = 0; j < 6; ++j) e += kHart6A[i][j] * std::pow(x[j] - kHart6P[i][j], 2);
        s -= kHartC[i] * std::exp(-e);
      }
      return s;
    }
    case 21:
      return shekel(x, 5);
    case 22:
      return shekel(x, 7);
    default:
      return shekel(x, 10);
  }
}

}  // namespace

BenchmarkFunction::BenchmarkFunction(int id, int dimension, std::uint64_t noise_seed)
    : id_(id), noise_seed_(noise_seed) {
  if (id < 1 || id > 23)
    throw std::invalid_argument(
        error_message("benchmark.id", std::to_string(id), "an integer in [1, 23]"));
  const Spec s = spec_of(id);
  int d = dimension == 0 ? s.dim : dimension;
  if (s.scalable && d < 2)
    throw std::invalid_argument(error_message("benchmark F" + std::to_string(id) + ".dimension",
                                              std::to_string(dimension), "an integer >= 2"));
  if (!s.scalable && d != s.dim)
    throw std::invalid_argument(error_message("benchmark F" + std::to_string(id) + ".dimension",
                                              std::to_string(dimension), std::to_string(s.dim)));
  bounds_.lower = Eigen::VectorXd::Constant(d, s.lo);
  bounds_.upper = Eigen::VectorXd::Constant(d, s.hi);
  if (id == 17) {  // Branin: x1 in [-5, 10], x2 in [0, 15]
    bounds_.lower << -5.0, 0.0;
    bounds_.upper << 10.0, 15.0;
  }
  minimiser_ = Eigen::VectorXd::Zero(d);
  switch (id) {
    case 5: minimiser_.setOnes(); break;
    case 6: minimiser_.setConstant(-0.5); break;
    case 8:
      minimiser_.setConstant(420.968746416797);
      f_min_ = -418.982887272433799807913601398 * d;
      break;
    case 12: minimiser_.setConstant(-1.0); break;
    case 13: minimiser_.setOnes(); break;
    case 14:
      minimiser_ << -31.978331114369, -31.978334880776;
      f_min_ = 0.998003837794449;
      break;
    case 15:
      minimiser_ << 0.192833452548, 0.190836241431, 0.123117293564, 0.135765991561;
      f_min_ = 3.07485987805e-4;
      break;
    case 16:
      minimiser_ << 0.089842013636, -0.712656403696;
      f_min_ = -1.03162845348988;
      break;
    case 17:
      minimiser_ << kPi, 2.275;
      f_min_ = 5.0 / (4.0 * kPi);  // 0.397887...
      break;
    case 18:
      minimiser_ << 0.0, -1.0;
      f_min_ = 3.0;
      break;
    case 19:
      minimiser_ << 0.114614340528, 0.555648850870, 0.852546953783;
      f_min_ = -3.86278214782076;
      break;
    case 20:
      minimiser_ << 0.201689509376, 0.150010692993, 0.476873976126, 0.275332432973, 0.311651617051,
          0.657300535063;
      f_min_ = -3.32236801141551;
      break;
    case 21:
      minimiser_ << 4.000037152634, 4.000133278689, 4.000037150709, 4.000133277229;
      f_min_ = -10.1531996790582;
      break;
    case 22:
      minimiser_ << 4.000572914652, 4.000689364725, 3.999489709167, 3.999606157473;
      f_min_ = -10.4029405668187;
      break;
    case 23:
      minimiser_ << 4.000746532266, 4.000592934432, 3.999663400547, 3.999509803508;
      f_min_ = -10.5364098166920;
      break;
    default: break;
  }
}

std::string BenchmarkFunction::name() const {
  std::string s = "F";  // (appending avoids a GCC 12 -Wrestrict false positive on "F" + ...)
  s += std::to_string(id_);
  return s;
}

std::string BenchmarkFunction::kind() const {
  if (id_ <= 7) return "unimodal";
  if (id_ <= 13) return "multimodal";
  return "fixed-dimension multimodal";
}

double BenchmarkFunction::value(const Eigen::VectorXd& x) const {
  const Eigen::Index n = x.size();
  if (n != bounds_.lower.size())
    throw std::invalid_argument(name() + ": x must have " + std::to_string(bounds_.lower.size()) +
                                " entries, got " + std::to_string(n));
  if (id_ <= 7) return unimodal(id_, x, noise_seed_);
  if (id_ <= 13) return multimodal(id_, x);
  return fixed_dimension(id_, x);
}

const std::vector<std::string>& benchmark_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (int i = 1; i <= 23; ++i) v.push_back(BenchmarkFunction(i).name());
    return v;
  }();
  return names;
}

std::unique_ptr<BenchmarkFunction> make_benchmark(const std::string& name, int dimension,
                                                  std::uint64_t noise_seed) {
  if (name.size() >= 2 && name.size() <= 3 && (name[0] == 'F' || name[0] == 'f') &&
      std::all_of(name.begin() + 1, name.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    const int id = std::stoi(name.substr(1));
    if (id >= 1 && id <= 23) return std::make_unique<BenchmarkFunction>(id, dimension, noise_seed);
  }
  throw std::invalid_argument("benchmark: unknown name '" + name + "', expected F1 ... F23");
}

}  // namespace delta::optim
