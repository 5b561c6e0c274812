#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "study/study.hpp"
#include "study/writers.hpp"

using namespace delta;

namespace {
study::Settings small(int threads = 1) {
  study::Settings s;
  s.runs = 6;
  s.population = 10;
  s.iterations = 15;
  s.seed = 77;
  s.threads = threads;
  return s;
}
std::vector<study::Contender> three() {
  return {{"iboa", "iboa", {}, false}, {"boa", "boa", {}, false}, {"pso", "pso", {}, false}};
}
}  // namespace

TEST(Study, RunsEveryCellAndIsIndependentOfThreads) {
  const auto cases = study::benchmark_cases({"F1", "F16"});
  const study::Result a = study::run_study(cases, three(), small(1));
  const study::Result b = study::run_study(cases, three(), small(2));
  ASSERT_EQ(a.runs.size(), 2u * 3u * 6u);
  ASSERT_EQ(a.cells.size(), 6u);
  for (std::size_t k = 0; k < a.runs.size(); ++k) {
    EXPECT_EQ(a.runs[k].value, b.runs[k].value);
    EXPECT_EQ(a.runs[k].seed, b.runs[k].seed);
  }
  // Runs are paired: run r has the same seed for every contender.
  EXPECT_EQ(a.runs[0].seed, a.runs[6].seed);
  EXPECT_EQ(a.runs[0].seed, study::run_seed(77, 0));
  const auto& ref = a.cell("F1", "iboa");
  EXPECT_EQ(ref.vs_reference.n, 0);
  EXPECT_EQ(ref.vs_reference.p, 1.0);
  const auto& boa = a.cell("F16", "boa");
  EXPECT_LE(boa.best, boa.median);
  EXPECT_LE(boa.median, boa.worst);
  EXPECT_EQ(boa.feasible_runs, 6);
  EXPECT_EQ(boa.reference_wins + boa.reference_losses <= 6, true);
  ASSERT_TRUE(a.friedman);
  ASSERT_EQ(a.friedman->mean_ranks.size(), 3u);
  EXPECT_NEAR(a.friedman->mean_ranks[0] + a.friedman->mean_ranks[1] + a.friedman->mean_ranks[2],
              6.0, 1e-12);
}

TEST(Study, EqualEvaluationsCapsTheOthersAtTheReferenceBudget) {
  auto s = small();
  s.equal_evaluations = true;
  const auto r = study::run_study(study::benchmark_cases({"F1"}), three(), s);
  const double ref = r.cell("F1", "iboa").mean_evaluations;
  const double pso = r.cell("F1", "pso").mean_evaluations;
  EXPECT_GE(pso, ref);
  EXPECT_LT(pso, ref + 10.0 + 1.0);  // at most one generation more
}

// A problem's finishing stage runs on every run's result: its best is the record's value, its
// evaluations are counted (and kept apart), and the equal-evaluation budget is the search's.
TEST(Study, FinishingStageRunsOnEveryResultAndIsCounted) {
  std::vector<study::ProblemCase> cases = study::benchmark_cases({"F1"});
  cases[0].finish = [](optim::OptimResult& out) -> std::int64_t {
    out.best.objective = -1.0;
    out.evaluations += 7;
    return 7;
  };
  study::Settings s = small();
  s.equal_evaluations = true;
  const auto plain = study::run_study(study::benchmark_cases({"F1"}), three(), s);
  const auto r = study::run_study(cases, three(), s);
  ASSERT_EQ(r.runs.size(), plain.runs.size());
  for (std::size_t k = 0; k < r.runs.size(); ++k) {
    EXPECT_EQ(r.runs[k].value, -1.0);
    EXPECT_EQ(r.runs[k].finish_evaluations, 7);
    EXPECT_EQ(r.runs[k].evaluations, plain.runs[k].evaluations + 7);
  }
}

TEST(Study, WritersProduceTablesAndCsv) {
  const auto r = study::run_study(study::benchmark_cases({"F1", "F9"}), three(), small());
  std::ostringstream md, runs, summary, curves;
  study::write_markdown(md, r, "Test study", "deltactl study --functions F1,F9");
  study::write_runs_csv(runs, r);
  study::write_summary_csv(summary, r);
  study::write_curves_csv(curves, r);
  EXPECT_NE(md.str().find("# Test study"), std::string::npos);
  EXPECT_NE(md.str().find("iboa vs boa"), std::string::npos);
  EXPECT_NE(md.str().find("### F9"), std::string::npos);
  EXPECT_NE(md.str().find("Friedman"), std::string::npos);
  auto lines = [](const std::string& t) { return std::count(t.begin(), t.end(), '\n'); };
  EXPECT_EQ(lines(runs.str()), 1 + 2 * 3 * 6);
  EXPECT_EQ(lines(summary.str()), 1 + 2 * 3);
  EXPECT_EQ(lines(curves.str()), 1 + 2 * 3 * 16);  // 15 iterations + the initial row
}

TEST(Study, WritersHandleASingleContender) {
  // One contender is the reference itself: no Friedman ranks (r.friedman is empty), no
  // comparisons; every writer still writes its rows (this used to read past an empty vector).
  auto s = small();
  s.reference = "iboa+";
  const auto r =
      study::run_study(study::benchmark_cases({"F1", "F9"}), {{"iboa+", "iboa+", {}, false}}, s);
  EXPECT_FALSE(r.friedman);
  std::ostringstream md, runs, summary, curves;
  study::write_markdown(md, r, "One contender", "");
  study::write_runs_csv(runs, r);
  study::write_summary_csv(summary, r);
  study::write_curves_csv(curves, r);
  EXPECT_NE(md.str().find("### F9"), std::string::npos);
  EXPECT_NE(md.str().find("| iboa+ |"), std::string::npos);
  EXPECT_EQ(md.str().find("## Friedman"), std::string::npos);
  EXPECT_EQ(md.str().find("## Table 4"), std::string::npos);
  auto lines = [](const std::string& t) { return std::count(t.begin(), t.end(), '\n'); };
  EXPECT_EQ(lines(runs.str()), 1 + 2 * 6);
  EXPECT_EQ(lines(summary.str()), 1 + 2);
  EXPECT_EQ(lines(curves.str()), 1 + 2 * 16);
  std::istringstream rows(summary.str());
  std::string row;
  std::getline(rows, row);  // header
  while (std::getline(rows, row)) EXPECT_EQ(row.substr(row.rfind(',') + 1), "nan") << row;
}

TEST(Study, ValidatesBeforeRunning) {
  const auto cases = study::benchmark_cases({"F1"});
  auto s = small();
  EXPECT_THROW(study::run_study({}, three(), s), std::invalid_argument);
  EXPECT_THROW(study::run_study(cases, {}, s), std::invalid_argument);
  auto dup = three();
  dup[2].label = "boa";
  EXPECT_THROW(study::run_study(cases, dup, s), std::invalid_argument);
  auto unknown = three();
  unknown[1].algorithm = "sa";
  EXPECT_THROW(study::run_study(cases, unknown, s), std::invalid_argument);
  s.reference = "ga";
  EXPECT_THROW(study::run_study(cases, three(), s), std::invalid_argument);
  s = small();
  s.runs = 0;
  EXPECT_THROW(study::run_study(cases, three(), s), std::invalid_argument);
  EXPECT_THROW(study::benchmark_cases({"F24"}), std::invalid_argument);
}

TEST(Study, PagmoPeersRunAtTheReferenceBudget) {
  if (!study::has_pagmo_peers()) GTEST_SKIP() << "built without pagmo";
  std::vector<study::Contender> c = {{"iboa", "iboa", {}, false}, {"pagmo-de", "de", {}, true}};
  const auto r = study::run_study(study::benchmark_cases({"F1"}), c, small());
  const double ref = r.cell("F1", "iboa").mean_evaluations;
  EXPECT_NEAR(r.cell("F1", "pagmo-de").mean_evaluations, ref, 10.0 + 1.0);
}

TEST(Study, ParsesContenderSpecs) {
  const auto c = study::parse_contender("iboa/v=0.4/no-secondary");
  EXPECT_EQ(c.label, "iboa/v=0.4/no-secondary");
  EXPECT_EQ(c.algorithm, "iboa");
  EXPECT_DOUBLE_EQ(c.options.fractional_order, 0.4);
  EXPECT_FALSE(c.options.secondary_search);
  EXPECT_TRUE(c.options.chaotic_init);
  EXPECT_TRUE(study::parse_contender("iboa/paper-memory").options.paper_memory);
  EXPECT_FALSE(study::parse_contender("iboa/no-chaos").options.chaotic_init);
  EXPECT_FALSE(study::parse_contender("iboa/no-memory").options.fractional_memory);
  EXPECT_TRUE(study::parse_contender("pagmo-de").pagmo);
  EXPECT_THROW(study::parse_contender("boa/no-chaos"), std::invalid_argument);
  EXPECT_THROW(study::parse_contender("iboa/v=1.5"), std::invalid_argument);
  EXPECT_THROW(study::parse_contender("iboa/fast"), std::invalid_argument);
  EXPECT_THROW(study::parse_contender("sa"), std::invalid_argument);
  EXPECT_EQ(study::parse_contenders("all").size(), 7u);  // iboa, iboa+, boa, hpsoboa, woa, ga, pso
  const auto plus = study::parse_contender("iboa+/qn=40");
  EXPECT_EQ(plus.algorithm, "iboa+");
  EXPECT_EQ(plus.options.secondary_evaluations, 40);
  EXPECT_TRUE(study::parse_contender("iboa/elite-qn/persistent-qn").options.persistent_quasi_newton);
  EXPECT_EQ(study::parse_contenders("ablation,iboa").size(), 5u);
  EXPECT_EQ(study::parse_contenders("orders").size(), 9u);
  EXPECT_THROW(study::parse_contenders("iboa,,boa"), std::invalid_argument);
}
