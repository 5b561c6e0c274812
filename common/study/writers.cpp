#include "study/writers.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace delta::study {
namespace {

std::string g(double v, int digits = 4) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}

std::string full(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

std::string pval(const optim::WilcoxonResult& w) {
  if (w.n == 0) return "1 (identical)";
  return g(w.p, 3) + (w.exact ? "" : "");
}

/// Rank of each contender's mean in the Friedman order (for bold-facing the best).
int friedman_index(const Result& r, const std::string& label) {
  for (std::size_t k = 0; k < r.contenders.size(); ++k)
    if (r.contenders[k] == label) return static_cast<int>(k);
  return -1;
}

/// The paper's Table 4 layout: p of the reference against each other contender per problem.
void write_comparisons(std::ostream& os, const Result& r) {
  const Settings& s = r.settings;
  os << "## Table 4 layout: p-values of " << s.reference << " vs each contender\n\n| function |";
  for (const auto& c : r.contenders)
    if (c != s.reference) os << " " << s.reference << " vs " << c << " |";
  os << "\n|---|";
  for (const auto& c : r.contenders)
    if (c != s.reference) os << "---|";
  os << "\n";
  for (const auto& p : r.problems) {
    os << "| " << p << " |";
    for (const auto& c : r.contenders) {
      if (c == s.reference) continue;
      const CellSummary& cs = r.cell(p, c);
      const CellSummary& rs = r.cell(p, s.reference);
      const char* mark = cs.vs_reference.p < 0.05 ? (rs.median < cs.median ? " +" : " −") : "";
      os << " " << pval(cs.vs_reference) << mark << " |";
    }
    os << "\n";
  }
  os << "\n(+: significant at 0.05 with the reference's median better; −: significant with it "
        "worse.)\n\n";
}

/// Friedman mean ranks, best first (needs r.friedman: two contenders or more).
void write_friedman(std::ostream& os, const Result& r) {
  const optim::FriedmanResult& fr = *r.friedman;
  os << "## Friedman mean ranks (over the problems, on the mean values)\n\n"
     << "| contender | mean rank |\n|---|---|\n";
  std::vector<std::size_t> order(r.contenders.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return fr.mean_ranks[a] < fr.mean_ranks[b];
  });
  for (std::size_t k : order)
    os << "| " << r.contenders[k] << " | " << g(fr.mean_ranks[k], 3) << " |\n";
  os << "\nFriedman chi-square " << g(fr.chi_square, 4) << ", p = " << g(fr.p, 3) << " ("
     << r.problems.size() << " problems, " << r.contenders.size() << " contenders).\n\n";
}

}  // namespace

void write_markdown(std::ostream& os, const Result& r, const std::string& title,
                    const std::string& command) {
  const Settings& s = r.settings;
  os << "# " << title << "\n\n";
  if (!command.empty()) os << "Made by:\n\n```\n" << command << "\n```\n\n";
  os << "Runs per cell: " << s.runs << "; population " << s.population << "; iterations "
     << s.iterations << "; master seed " << s.seed << " (run r uses Rng::derived(seed, r), the "
     << "same for every contender, so runs are paired); reference: `" << s.reference << "`. "
     << (s.equal_evaluations
             ? "Every contender other than the reference stops at the reference's mean number "
               "of evaluations on each problem."
             : "optim contenders run the same number of iterations (the paper's protocol); "
               "their evaluation counts differ and are shown.")
     << " pagmo peers (if any) run at the reference's mean evaluations. Values are the best "
        "objective of each run (lower is better). p: two-sided Wilcoxon signed-rank test of "
        "the reference against the contender over the paired runs (exact for n <= 25 non-zero "
        "differences, else normal with tie and continuity correction); W/L: runs in which the "
        "reference was better / worse.\n\n";

  if (r.contenders.size() < 2) {
    // A single contender is the reference: no p-values against it and nothing to rank.
    os << "One contender (the reference): no comparisons and no Friedman ranks.\n\n";
  } else {
    write_comparisons(os, r);
    write_friedman(os, r);
  }

  os << "## Per problem\n\n";
  for (const auto& p : r.problems) {
    os << "### " << p << "\n\n| contender | mean | std | best | median | worst | evaluations "
          "| feasible | p vs " << s.reference << " | W/L |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : r.contenders) {
      const CellSummary& cs = r.cell(p, c);
      os << "| " << c << " | " << g(cs.mean) << " | " << g(cs.std) << " | " << g(cs.best)
         << " | " << g(cs.median) << " | " << g(cs.worst) << " | "
         << g(cs.mean_evaluations, 6) << " | " << cs.feasible_runs << "/" << s.runs << " | "
         << (c == s.reference ? std::string("—") : pval(cs.vs_reference)) << " | "
         << (c == s.reference ? std::string("—")
                              : std::to_string(cs.reference_wins) + "/" +
                                    std::to_string(cs.reference_losses))
         << " |\n";
    }
    os << "\n";
  }
}

void write_runs_csv(std::ostream& os, const Result& r) {
  os << "problem,contender,run,seed,value,feasible,evaluations\n";
  for (const auto& x : r.runs)
    os << x.problem << "," << x.contender << "," << x.run << "," << x.seed << "," << full(x.value)
       << "," << (x.feasible ? 1 : 0) << "," << x.evaluations << "\n";
}

void write_summary_csv(std::ostream& os, const Result& r) {
  os << "problem,contender,mean,std,best,median,worst,mean_evaluations,feasible_runs,w_plus,"
        "w_minus,p_vs_reference,reference_wins,reference_losses,friedman_mean_rank\n";
  for (const auto& c : r.cells) {
    // No rank with a single contender (r.friedman is empty): nan, as for any missing number.
    const int k = friedman_index(r, c.contender);
    const double rank = r.friedman && k >= 0 ? r.friedman->mean_ranks[static_cast<std::size_t>(k)]
                                             : std::numeric_limits<double>::quiet_NaN();
    os << c.problem << "," << c.contender << "," << full(c.mean) << "," << full(c.std) << ","
       << full(c.best) << "," << full(c.median) << "," << full(c.worst) << ","
       << full(c.mean_evaluations) << "," << c.feasible_runs << "," << full(c.vs_reference.w_plus)
       << "," << full(c.vs_reference.w_minus) << "," << full(c.vs_reference.p) << ","
       << c.reference_wins << "," << c.reference_losses << ","
       << full(rank) << "\n";
  }
}

void write_curves_csv(std::ostream& os, const Result& r) {
  os << "problem,contender,row,mean_evaluations,mean_best,median_best\n";
  const auto runs = static_cast<std::size_t>(r.settings.runs);
  for (std::size_t start = 0; start + runs <= r.runs.size(); start += runs) {
    std::size_t len = r.runs[start].curve.size();
    for (std::size_t k = 0; k < runs; ++k) len = std::min(len, r.runs[start + k].curve.size());
    for (std::size_t row = 0; row < len; ++row) {
      std::vector<double> v;
      double evals = 0.0;
      for (std::size_t k = 0; k < runs; ++k) {
        v.push_back(r.runs[start + k].curve[row]);
        evals += static_cast<double>(r.runs[start + k].curve_evaluations[row]);
      }
      std::sort(v.begin(), v.end());
      double mean = 0.0;
      for (double x : v) mean += x;
      mean /= static_cast<double>(runs);
      const std::size_t m = runs / 2;
      const double median = runs % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
      os << r.runs[start].problem << "," << r.runs[start].contender << "," << row << ","
         << full(evals / static_cast<double>(runs)) << "," << full(mean) << "," << full(median)
         << "\n";
    }
  }
}

void write_all(const std::string& dir, const Result& r, const std::string& title,
               const std::string& command) {
  std::filesystem::create_directories(dir);
  auto open = [&](const std::string& name) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    std::ofstream f(path);
    if (!f) throw std::runtime_error("study: cannot write " + path);
    return f;
  };
  {
    auto f = open("report.md");
    write_markdown(f, r, title, command);
  }
  {
    auto f = open("runs.csv");
    write_runs_csv(f, r);
  }
  {
    auto f = open("summary.csv");
    write_summary_csv(f, r);
  }
  {
    auto f = open("curves.csv");
    write_curves_csv(f, r);
  }
}

}  // namespace delta::study
