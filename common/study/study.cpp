#include "study/study.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cmath>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>

#include "optim/benchmark_functions.hpp"
#include "optim/population.hpp"
#include "optim/rng.hpp"
#ifdef DELTA_HAVE_PAGMO
#include "optim/pagmo_peers.hpp"
#endif

namespace delta::study {
namespace {

/// Runs task(i) for i in [0, n) on up to `threads` threads; the first exception is rethrown.
void parallel_for(int n, int threads, const std::function<void(int)>& task) {
  const int t = std::max(1, std::min(threads, n));
  if (t == 1) {
    for (int i = 0; i < n; ++i) task(i);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex m;
  std::vector<std::thread> pool;
  for (int k = 0; k < t; ++k)
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) {
        try {
          task(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(m);
          if (!error) error = std::current_exception();
        }
      }
    });
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

RunRecord to_record(const optim::OptimResult& r, bool keep_curve) {
  RunRecord rec;
  rec.feasible = r.best.feasible();
  rec.value = rec.feasible ? r.best.objective : optim::merit(r.best);
  rec.evaluations = r.evaluations;
  rec.best_x = r.best_x;
  if (keep_curve)
    for (const auto& row : r.log) {
      rec.curve.push_back(row.best);
      rec.curve_evaluations.push_back(row.evaluations);
    }
  return rec;
}

CellSummary summarize(const std::vector<const RunRecord*>& runs) {
  CellSummary c;
  std::vector<double> v;
  double evals = 0.0;
  for (const RunRecord* r : runs) {
    v.push_back(r->value);
    evals += static_cast<double>(r->evaluations);
    c.feasible_runs += r->feasible ? 1 : 0;
  }
  const auto n = static_cast<double>(v.size());
  c.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : v) ss += (x - c.mean) * (x - c.mean);
  c.std = v.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;  // sample standard deviation
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  c.best = s.front();
  c.worst = s.back();
  const std::size_t m = s.size() / 2;
  c.median = s.size() % 2 == 1 ? s[m] : 0.5 * (s[m - 1] + s[m]);
  c.mean_evaluations = evals / n;
  return c;
}

}  // namespace

std::uint64_t run_seed(std::uint64_t seed, int run) {
  return optim::Rng::derived(seed, static_cast<std::uint64_t>(run)).next_u64();
}

bool has_pagmo_peers() {
#ifdef DELTA_HAVE_PAGMO
  return true;
#else
  return false;
#endif
}

const CellSummary& Result::cell(const std::string& problem, const std::string& contender) const {
  for (const auto& c : cells)
    if (c.problem == problem && c.contender == contender) return c;
  throw std::invalid_argument("study: no cell (" + problem + ", " + contender + ")");
}

std::vector<ProblemCase> benchmark_cases(const std::vector<std::string>& names) {
  const std::vector<std::string>& list = names.empty() ? optim::benchmark_names() : names;
  std::vector<ProblemCase> out;
  for (const auto& n : list) {
    const auto probe = optim::make_benchmark(n);  // validates the name now
    const int id = probe->id();
    out.push_back({probe->name(), [id](int run) -> std::unique_ptr<optim::Problem> {
                     return std::make_unique<optim::BenchmarkFunction>(
                         id, 0, static_cast<std::uint64_t>(run) + 1);
                   },
                   {}});
  }
  return out;
}

std::vector<Contender> default_contenders(bool with_pagmo) {
  std::vector<Contender> out;
  for (const auto& n : optim::algorithm_names())
    if (n != "cmaes") out.push_back({n, n, {}, false});  // "all": the paper's six and iboa+
#ifdef DELTA_HAVE_PAGMO
  if (with_pagmo)
    for (const auto& n : optim::pagmo_peer_names()) out.push_back({"pagmo-" + n, n, {}, true});
#else
  if (with_pagmo)
    throw std::invalid_argument("study: pagmo peers requested but this build has no pagmo");
#endif
  return out;
}

Contender parse_contender(const std::string& spec) {
  if (spec.rfind("pagmo-", 0) == 0) {
    const std::string peer = spec.substr(6);
#ifdef DELTA_HAVE_PAGMO
    const auto& names = optim::pagmo_peer_names();
    if (std::find(names.begin(), names.end(), peer) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("study: unknown pagmo peer '" + peer + "' in '" + spec +
                                  "', expected one of " + list);
    }
#endif
    return {spec, peer, {}, true};
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t slash = spec.find('/', start);
    parts.push_back(spec.substr(start, slash == std::string::npos ? std::string::npos
                                                                  : slash - start));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  Contender c{spec, parts[0], {}, false};
  const auto& names = optim::algorithm_names();
  if (std::find(names.begin(), names.end(), c.algorithm) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("study: unknown algorithm '" + c.algorithm + "' in '" + spec +
                                "', expected one of " + list + " or pagmo-<peer>");
  }
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const std::string& m = parts[k];
    if (c.algorithm != "iboa" && c.algorithm != "iboa+")
      throw std::invalid_argument("study: modifier '" + m + "' in '" + spec +
                                  "' applies to iboa and iboa+ only");
    if (m == "no-chaos") {
      c.options.chaotic_init = false;
    } else if (m == "no-memory") {
      c.options.fractional_memory = false;
    } else if (m == "no-secondary") {
      c.options.secondary_search = false;
    } else if (m == "paper-memory") {
      c.options.paper_memory = true;
    } else if (m == "elite-qn") {
      c.options.elite_local_search = true;
    } else if (m == "persistent-qn") {
      c.options.persistent_quasi_newton = true;
    } else if (m.rfind("qn=", 0) == 0) {
      char* end = nullptr;
      const long e = std::strtol(m.c_str() + 3, &end, 10);
      if (m.size() == 3 || *end != '\0' || e < 2 || e > 100000)
        throw std::invalid_argument("study: secondary-search evaluations in '" + spec +
                                    "' must be an integer in [2, 100000], got '" + m.substr(3) +
                                    "'");
      c.options.secondary_evaluations = static_cast<int>(e);
    } else if (m.rfind("v=", 0) == 0) {
      char* end = nullptr;
      const double v = std::strtod(m.c_str() + 2, &end);
      if (m.size() == 2 || *end != '\0' || !(v > 0.0 && v < 1.0))
        throw std::invalid_argument("study: fractional order in '" + spec +
                                    "' must be in (0, 1), got '" + m.substr(2) + "'");
      c.options.fractional_order = v;
    } else {
      throw std::invalid_argument("study: unknown modifier '" + m + "' in '" + spec +
                                  "', expected no-chaos, no-memory, no-secondary, "
                                  "paper-memory, elite-qn, persistent-qn, qn=<evaluations> or v=<order>");
    }
  }
  return c;
}

std::vector<Contender> parse_contenders(const std::string& list) {
  std::vector<std::string> specs;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = list.find(',', start);
    const std::string w =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (w == "all") {
      // The paper's six and iboa+ (the committed studies' group); cmaes is named on its own.
      for (const auto& n : optim::algorithm_names())
        if (n != "cmaes") specs.push_back(n);
    } else if (w == "pagmo") {
#ifdef DELTA_HAVE_PAGMO
      for (const auto& n : optim::pagmo_peer_names()) specs.push_back("pagmo-" + n);
#else
      throw std::invalid_argument("study: 'pagmo' requested but this build has no pagmo");
#endif
    } else if (w == "ablation") {
      for (const char* s : {"iboa", "iboa/no-chaos", "iboa/no-memory", "iboa/no-secondary",
                            "iboa/paper-memory"})
        specs.emplace_back(s);
    } else if (w == "orders") {
      for (int k = 1; k <= 9; ++k) specs.push_back("iboa/v=0." + std::to_string(k));
    } else if (!w.empty()) {
      specs.push_back(w);
    } else {
      throw std::invalid_argument("study: empty name in the contender list '" + list + "'");
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::vector<Contender> out;
  std::set<std::string> seen;
  for (const auto& s : specs)
    if (seen.insert(s).second) out.push_back(parse_contender(s));
  return out;
}

namespace {

/// Checks the settings and the contenders before anything runs; returns the reference's index.
int check_study(const std::vector<ProblemCase>& problems, const std::vector<Contender>& contenders,
                const Settings& s) {
  optim::check_param("study", "runs", static_cast<long long>(s.runs), 1, 10000);
  optim::check_param("study", "population", static_cast<long long>(s.population), 3, 100000);
  optim::check_param("study", "iterations", static_cast<long long>(s.iterations), 1, 1000000);
  optim::check_param("study", "threads", static_cast<long long>(s.threads), 1, 256);
  if (problems.empty()) throw std::invalid_argument("study: no problems");
  if (contenders.empty()) throw std::invalid_argument("study: no contenders");
  std::set<std::string> labels;
  int ref = -1;
  for (std::size_t k = 0; k < contenders.size(); ++k) {
    const Contender& c = contenders[k];
    if (!labels.insert(c.label).second)
      throw std::invalid_argument("study: contender label '" + c.label + "' appears twice");
    if (c.label == s.reference) ref = static_cast<int>(k);
    if (c.pagmo) {
#ifdef DELTA_HAVE_PAGMO
      const auto& names = optim::pagmo_peer_names();
      if (std::find(names.begin(), names.end(), c.algorithm) == names.end())
        throw std::invalid_argument("study: unknown pagmo peer '" + c.algorithm + "'");
#else
      throw std::invalid_argument("study: contender '" + c.label +
                                  "' needs pagmo, which this build does not have");
#endif
    } else {
      optim::AlgorithmOptions o = c.options;
      o.population = s.population;
      (void)optim::make_optimizer(c.algorithm, o);  // throws on unknown names / bad options
    }
  }
  if (ref < 0)
    throw std::invalid_argument("study: reference '" + s.reference + "' is not a contender");
  if (contenders[static_cast<std::size_t>(ref)].pagmo)
    throw std::invalid_argument("study: the reference must be an optim algorithm");
  return ref;
}

/// The runs of a study, one slot per (problem p, contender c, run r).
struct RunTable {
  std::vector<RunRecord>& runs;
  std::size_t contenders;
  int runs_per_cell;
  RunRecord& operator()(std::size_t p, int c, int r) const {
    return runs[(p * contenders + static_cast<std::size_t>(c)) *
                    static_cast<std::size_t>(runs_per_cell) +
                static_cast<std::size_t>(r)];
  }
};

/// Run r of contender con on problem pc; eval_budget > 0 caps its evaluations.
RunRecord run_one(const ProblemCase& pc, const Contender& con, const Settings& s, int r,
                  std::int64_t eval_budget) {
  const auto problem = pc.make(r);
  const std::uint64_t seed = run_seed(s.seed, r);
  optim::OptimResult out;
  if (con.pagmo) {
#ifdef DELTA_HAVE_PAGMO
    out = optim::run_pagmo_peer(con.algorithm, *problem, s.population, eval_budget, seed);
#endif
  } else {
    optim::AlgorithmOptions o = con.options;
    o.population = s.population;
    const auto opt = optim::make_optimizer(con.algorithm, o);
    optim::Budget b{s.iterations, 0};
    if (eval_budget > 0) {
      // Schedules (WOA's a, PSO's w, BOA's c) follow the iteration budget, so give the
      // generations the evaluation budget allows (N - 1 per generation covers GA's elite).
      const std::int64_t per_gen = std::max(1, s.population - 1);
      const std::int64_t gens = (eval_budget - s.population + per_gen - 1) / per_gen;
      b = {static_cast<int>(std::clamp<std::int64_t>(gens, 1, 100000000)), eval_budget};
    }
    out = opt->minimize(*problem, b, seed);
  }
  const std::int64_t finish_evaluations = pc.finish ? pc.finish(out) : 0;
  RunRecord rec = to_record(out, s.curves);
  rec.finish_evaluations = finish_evaluations;
  rec.problem = pc.name;
  rec.contender = con.label;
  rec.run = r;
  rec.seed = seed;
  return rec;
}

/// Summaries of every cell, Wilcoxon against the reference, Friedman on means, into res.
void summarize_study(const std::vector<ProblemCase>& problems,
                     const std::vector<Contender>& contenders, const Settings& s, int ref,
                     const RunTable& slot, Result& res) {
  const int nc = static_cast<int>(contenders.size());
  std::vector<std::vector<double>> table(problems.size(), std::vector<double>(contenders.size()));
  for (std::size_t p = 0; p < problems.size(); ++p) {
    std::vector<double> refv;
    for (int r = 0; r < s.runs; ++r) refv.push_back(slot(p, ref, r).value);
    for (int c = 0; c < nc; ++c) {
      std::vector<const RunRecord*> recs;
      std::vector<double> v;
      for (int r = 0; r < s.runs; ++r) {
        recs.push_back(&slot(p, c, r));
        v.push_back(slot(p, c, r).value);
      }
      CellSummary cs = summarize(recs);
      cs.problem = problems[p].name;
      cs.contender = contenders[static_cast<std::size_t>(c)].label;
      cs.vs_reference = optim::wilcoxon_signed_rank(refv, v);
      for (int r = 0; r < s.runs; ++r) {
        cs.reference_wins += refv[static_cast<std::size_t>(r)] < v[static_cast<std::size_t>(r)];
        cs.reference_losses += refv[static_cast<std::size_t>(r)] > v[static_cast<std::size_t>(r)];
      }
      table[p][static_cast<std::size_t>(c)] = cs.mean;
      res.cells.push_back(std::move(cs));
    }
  }
  if (contenders.size() >= 2) res.friedman = optim::friedman(table);
}

}  // namespace

Result run_study(const std::vector<ProblemCase>& problems, const std::vector<Contender>& contenders,
                 const Settings& s, const Progress& progress) {
  // Validate everything before running anything.
  const int ref = check_study(problems, contenders, s);

  Result res;
  res.settings = s;
  for (const auto& p : problems) res.problems.push_back(p.name);
  for (const auto& c : contenders) res.contenders.push_back(c.label);
  const int nc = static_cast<int>(contenders.size());
  const int total = static_cast<int>(problems.size()) * nc;
  int done = 0;

  res.runs.resize(problems.size() * contenders.size() * static_cast<std::size_t>(s.runs));
  const RunTable slot{res.runs, contenders.size(), s.runs};
  auto run_cell = [&](std::size_t p, int c, std::int64_t eval_budget) {
    const Contender& con = contenders[static_cast<std::size_t>(c)];
    parallel_for(s.runs, s.threads,
                 [&](int r) { slot(p, c, r) = run_one(problems[p], con, s, r, eval_budget); });
  };

  for (std::size_t p = 0; p < problems.size(); ++p) {
    // The reference first: its mean evaluations set the budget of the peers.
    run_cell(p, ref, 0);
    double ref_evals = 0.0;
    // The search's evaluations: every contender's result gets the same finishing stage.
    for (int r = 0; r < s.runs; ++r)
      ref_evals += static_cast<double>(slot(p, ref, r).evaluations -
                                       slot(p, ref, r).finish_evaluations);
    const auto budget = static_cast<std::int64_t>(std::llround(ref_evals / s.runs));
    if (progress)
      progress(problems[p].name, contenders[static_cast<std::size_t>(ref)].label, ++done, total);
    for (int c = 0; c < nc; ++c) {
      if (c == ref) continue;
      const bool at_budget = contenders[static_cast<std::size_t>(c)].pagmo || s.equal_evaluations;
      run_cell(p, c, at_budget ? budget : 0);
      if (progress)
        progress(problems[p].name, contenders[static_cast<std::size_t>(c)].label, ++done, total);
    }
  }

  summarize_study(problems, contenders, s, ref, slot, res);
  return res;
}

}  // namespace delta::study
