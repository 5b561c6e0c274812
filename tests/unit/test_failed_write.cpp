// A write that fails half-way (here: the file-size limit, RLIMIT_FSIZE, as a full disk would)
// leaves the old files intact and no temporary behind: a plan folder (plan --out), one file
// written safely (how the report's figures and execution.csv are written inside the staging
// folder of their output folder; test_output_folder.cpp has the folders themselves).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "planning/config.hpp"
#include "planning/plan_io.hpp"
#include "planning/planner.hpp"
#include "planning/safe_files.hpp"
#include "planning_fixtures.hpp"

namespace delta::planning {
namespace {

namespace fs = std::filesystem;

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Files of a folder with their contents.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    out[e.path().filename().string()] = text_of(e.path());
  return out;
}

/// While alive, no file may grow beyond `bytes` (write() fails with EFBIG; SIGXFSZ ignored).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit r = old_;
    r.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &r);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
};

class FailedWriteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("delta-failed-write-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FailedWriteTest, PlanFolderKeepsTheOldPlanWhenAWriteFailsHalfWay) {
  TaskConfig cfg = test::paper_config();
  cfg.optimizer.algorithm = "none";
  const PlanResult old_plan = plan(cfg);
  write_plan_dir(dir_.string(), old_plan, cfg);
  const auto before = snapshot(dir_);
  ASSERT_EQ(before.size(), 5u);
  const std::size_t small =
      std::max(text_of(dir_ / "plan.yaml").size(), text_of(dir_ / "plan.json").size());
  ASSERT_GT(text_of(dir_ / "trajectory.csv").size(), 4 * small);

  cfg.optimizer.algorithm = "iboa";
  cfg.optimizer.population = 10;
  cfg.optimizer.iterations = 3;
  const PlanResult new_plan = plan(cfg);
  {
    // plan.yaml and plan.json fit, trajectory.csv does not: the failure comes half-way.
    const FileSizeLimit limit(2 * small);
    EXPECT_THROW(write_plan_dir(dir_.string(), new_plan, cfg), IoError);
  }
  EXPECT_EQ(snapshot(dir_), before) << "the old plan's files changed or temporaries were left";
}

TEST_F(FailedWriteTest, OneFileWrittenSafelyKeepsItsOldContent) {
  const fs::path csv = dir_ / "execution.csv";
  write_file_safely(csv.string(), "old execution\n");
  {
    const FileSizeLimit limit(16);
    EXPECT_THROW(write_file_safely(csv.string(), std::string(4096, 'x')), IoError);
  }
  EXPECT_EQ(text_of(csv), "old execution\n");
  EXPECT_EQ(snapshot(dir_).size(), 1u) << "a temporary was left";
}

}  // namespace
}  // namespace delta::planning
