// Seeded config fuzzer: a few hundred mutations of deploy/config/paper.yaml (numbers replaced by
// hostile values, lines dropped, duplicated or swapped, tags, quotes, extra documents, truncation).
// Every run must end as deltactl would map it to a documented exit code — 0 (planned), 1 (the
// baseline is unreachable) or 2 (a ConfigError naming a field that exists) — within 10 s each.
// Anything else (another exception, a field that names nothing) is a failure.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "planning/config.hpp"
#include "planning/planner.hpp"
#include "planning/strict_yaml.hpp"
#include "planning_fixtures.hpp"

namespace delta::planning {
namespace {

std::vector<std::string> paper_lines() {
  std::ifstream in(test::paper_yaml_path());
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

const std::vector<std::string> kHostile = {
    "0",
    "-1",
    "1e308",
    "-1e308",
    "4.9e-324",
    "1e-300",
    "1e-9",
    ".nan",
    ".inf",
    "-.inf",
    "9223372036854775808",
    "18446744073709551616",
    "abc",
    "\"600\"",
    "'0.5'",
    "",
    "[]",
    "{}",
    "[1, 2]",
    "!!str 5",
    "0x10",
    "1_000",
    "2000000000",
    "-0",
    "1e5",
    "0.0000001",
    "~",
    "null",
    "true",
    "&a 1",
};

/// One seeded mutation of the paper's file.
std::string mutate(std::vector<std::string> lines, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  const int kind = static_cast<int>(rng() % 8);
  const std::size_t i = pick(lines.size());
  switch (kind) {
    case 0:
    case 1:
    case 2: {  // a value after "key:" or an element of a list becomes hostile
      std::size_t tries = 0, at = i;
      while (tries++ < lines.size() && lines[at].find(':') == std::string::npos)
        at = pick(lines.size());
      std::string& l = lines[at];
      const auto colon = l.find(':');
      if (colon != std::string::npos) {
        const auto hash = l.find('#');
        l = l.substr(0, colon + 1) + " " + kHostile[pick(kHostile.size())] +
            (hash != std::string::npos && hash > colon ? "  " + l.substr(hash) : "");
      }
      break;
    }
    case 3:
      lines.erase(lines.begin() + static_cast<long>(i));
      break;
    case 4:
      lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
      break;
    case 5:
      std::swap(lines[i], lines[pick(lines.size())]);
      break;
    case 6:
      lines.push_back(rng() % 2 ? "---" : "extra: 1"), lines.push_back("x: [1");
      break;
    case 7: {  // truncated file
      std::string all;
      for (const auto& l : lines) all += l + "\n";
      return all.substr(0, pick(all.size()));
    }
  }
  std::string all;
  for (const auto& l : lines) all += l + "\n";
  return all;
}

/// The field is one of the format's sections, or a key the (mutated) file itself wrote.
bool field_exists(const std::string& field, const std::string& text) {
  static const std::set<std::string> top = {"geometry",  "key_points", "limits",    "offset_box_m",
                                            "intervals", "objective",  "optimizer", "sampling",
                                            "file",      "config"};
  const std::string head = field.substr(0, field.find_first_of(".["));
  return top.count(head) != 0 || (!head.empty() && text.find(head) != std::string::npos);
}

TEST(ConfigFuzz, EveryMutationEndsInADocumentedOutcomeNamingAField) {
  const std::vector<std::string> lines = paper_lines();
  std::mt19937_64 rng(14);  // seeded: the same mutations every run
  int ok = 0, unreachable = 0, config_errors = 0;
  for (int run = 0; run < 300; ++run) {
    const std::string text = mutate(lines, rng);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      TaskConfig cfg = parse_config(parse_strict_yaml(text, "mutation.yaml"));
      cfg.optimizer.algorithm = "none";  // the baseline and its checks; the search is bounded too
      const PlanResult r = plan(cfg, PlanOptions{});
      EXPECT_TRUE(std::string(to_string(r.status)) == "ok" || std::string(to_string(r.status)) == "limits_violated") << std::string(to_string(r.status));
      ++ok;
    } catch (const ConfigError& e) {
      ++config_errors;
      EXPECT_TRUE(field_exists(e.field(), text))
          << "run " << run << ": field '" << e.field() << "' names nothing: " << e.what() << "\n"
          << text;
      // A NaN the mutation typed is echoed as the value ("got nan"); any other "nan" is a
      // derived quantity (e.g. a discriminant) leaking into the message.
      std::string what = e.what();
      for (std::size_t at; (at = what.find("got nan")) != std::string::npos;) what.erase(at, 7);
      EXPECT_EQ(what.find("nan"), std::string::npos) << e.what();
    } catch (const std::runtime_error& e) {  // compute_baseline: out of reach (exit 1)
      ++unreachable;
      EXPECT_EQ(std::string(e.what()).rfind("baseline:", 0), 0u)
          << "run " << run << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "run " << run << ": undocumented outcome: " << e.what() << "\n" << text;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(s, 10.0) << "run " << run << " took " << s << " s\n" << text;
  }
  EXPECT_GT(config_errors, 100);
  EXPECT_GT(ok, 0);
  std::cout << "config fuzzer: " << ok << " planned, " << unreachable << " unreachable, "
            << config_errors << " config errors of 300\n";
}

}  // namespace
}  // namespace delta::planning
