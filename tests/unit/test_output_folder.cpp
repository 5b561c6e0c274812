// Output folders are written whole or not at all (planning/safe_files.hpp): the new version is
// built beside the old one and swapped in; a failure before the swap (a full filesystem, a target
// turned into a symlink) leaves the old folder byte-identical and no staging folder; symlinks on
// the way are refused; a replaced plan folder keeps nothing of the older plan; an execution
// folder keeps the plan's files and drops the report drawn from the older data.

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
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

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

/// Every entry under `dir` (relative path -> content; folders as "<dir>", symlinks as "-> target").
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string rel = fs::relative(it->path(), dir).string();
    if (it->is_symlink())
      out[rel] = "-> " + fs::read_symlink(it->path()).string();
    else if (it->is_directory())
      out[rel] = "<dir>";
    else
      out[rel] = text_of(it->path());
  }
  return out;
}

/// Names in `dir` that look like a staging folder or a temporary.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos)
      out.push_back(e.path().filename().string());
  return out;
}

const PlanResult& small_plan(const TaskConfig& cfg) {
  static const PlanResult r = plan(cfg);
  return r;
}

TaskConfig baseline_config() {
  TaskConfig cfg = test::paper_config();
  cfg.optimizer.algorithm = "none";
  return cfg;
}

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("delta-output-folder-" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    dir_ = root_ / "plan";
  }
  void TearDown() override {
    if (mounted_) ::umount2(root_.c_str(), MNT_DETACH);
    fs::remove_all(root_);
  }
  /// An old plan folder with a report, an execution and a file of the front.
  void write_old_plan() {
    write_plan_dir(dir_.string(), small_plan(cfg_), cfg_);
    fs::create_directories(dir_ / "report" / "gnuplot");
    put(dir_ / "report" / "report.md", "old report\n");
    put(dir_ / "report" / "gnuplot" / "a.dat", "1 2\n");
    put(dir_ / "execution.csv", "old execution\n");
    put(dir_ / "pareto.csv", "old front\n");
  }
  TaskConfig cfg_ = baseline_config();
  fs::path root_, dir_;
  bool mounted_ = false;
};

TEST_F(OutputFolderTest, ANewFolderAppearsWholeAtTheCommit) {
  {
    OutputFolder f(dir_.string(), FolderKind::plan);
    f.write("plan.yaml", "a\n");
    f.write("plan.json", "{}\n");
    EXPECT_FALSE(fs::exists(dir_)) << "visible before the commit";
    EXPECT_EQ(fs::path(f.staging()).parent_path(), root_);
    f.commit();
  }
  EXPECT_EQ(tree(dir_),
            (std::map<std::string, std::string>{{"plan.json", "{}\n"}, {"plan.yaml", "a\n"}}));
  EXPECT_TRUE(leftovers(root_).empty());
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(fs::status(dir_).permissions(), static_cast<fs::perms>(0777 & ~mask));
}

TEST_F(OutputFolderTest, ForceReplacesThePlanFolderWithNoStaleEntry) {
  write_old_plan();
  fs::permissions(dir_, static_cast<fs::perms>(0750));
  write_plan_dir(dir_.string(), small_plan(cfg_), cfg_);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"baseline.csv", "convergence.csv", "plan.json",
                                             "plan.yaml", "trajectory.csv"}));
  EXPECT_EQ(fs::status(dir_).permissions(), static_cast<fs::perms>(0750)) << "the folder's mode";
  EXPECT_TRUE(leftovers(root_).empty());
}

TEST_F(OutputFolderTest, AFullFilesystemHalfWayLeavesTheOldFolderByteIdentical) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  if (::mount("tmpfs", root_.c_str(), "tmpfs", 0, "size=8m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs: " << std::strerror(errno);
  mounted_ = true;
  write_old_plan();
  const auto before = tree(dir_);
  const std::size_t small = text_of(dir_ / "plan.yaml").size() + text_of(dir_ / "plan.json").size();
  ASSERT_GT(text_of(dir_ / "trajectory.csv").size(), 4 * small + 65536);
  // Fill the filesystem but for room for plan.yaml and plan.json: trajectory.csv does not fit.
  struct statvfs vfs {};
  ASSERT_EQ(::statvfs(root_.c_str(), &vfs), 0);
  const std::uintmax_t free_bytes = static_cast<std::uintmax_t>(vfs.f_bavail) * vfs.f_bsize;
  const std::uintmax_t keep = 2 * small + 65536;
  ASSERT_GT(free_bytes, keep);
  put(root_ / "filler", std::string(free_bytes - keep, 'f'));
  TaskConfig cfg = test::paper_config();
  cfg.optimizer.population = 8;
  cfg.optimizer.iterations = 2;
  try {
    write_plan_dir(dir_.string(), plan(cfg), cfg);
    FAIL() << "the write did not fail";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv"), std::string::npos) << e.what();
  }
  EXPECT_EQ(tree(dir_), before) << "the old plan folder changed";
  EXPECT_TRUE(leftovers(root_).empty()) << "a staging folder was left";
}

TEST_F(OutputFolderTest, ATargetTurnedIntoASymlinkBeforeTheSwapIsRefused) {
  write_old_plan();
  const fs::path moved = root_ / "moved";
  OutputFolder f(dir_.string(), FolderKind::plan);
  f.write("plan.yaml", "new\n");
  fs::rename(dir_, moved);
  fs::create_directory_symlink(moved, dir_);
  const auto before = tree(moved);
  EXPECT_THROW(f.commit(), IoError);
  EXPECT_TRUE(fs::is_symlink(dir_));
  EXPECT_EQ(tree(moved), before) << "the symlink's target changed";
}

TEST_F(OutputFolderTest, SymlinksOnTheWayAreRefused) {
  fs::create_directories(root_ / "real");
  fs::create_directory_symlink(root_ / "real", root_ / "link");
  for (const fs::path& p : {root_ / "link", root_ / "link" / "sub", root_ / "link" / "a" / "b"}) {
    try {
      OutputFolder f(p.string(), FolderKind::plan);
      FAIL() << p << " was accepted";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("symlink"), std::string::npos) << e.what();
    }
    EXPECT_THROW(check_output({p.string(), plan_dir_entries(), true, "--out"}), IoError) << p;
  }
  EXPECT_TRUE(fs::is_empty(root_ / "real")) << "written through the symlink";
  // A symlink inside the old folder is refused too (it is neither followed nor replaced).
  write_old_plan();
  fs::create_symlink(root_ / "real", dir_ / "convergence.csv.link");
  const auto before = tree(dir_);
  EXPECT_THROW(write_plan_dir(dir_.string(), small_plan(cfg_), cfg_), IoError);
  EXPECT_EQ(tree(dir_), before);
}

TEST_F(OutputFolderTest, AFolderHoldingOtherFilesIsNotReplaced) {
  write_old_plan();
  put(dir_ / "notes.txt", "mine\n");
  const auto before = tree(dir_);
  try {
    check_output({dir_.string(), plan_dir_entries(), true, "--out"});
    FAIL() << "accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt' is not part of"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(write_plan_dir(dir_.string(), small_plan(cfg_), cfg_), IoError);
  EXPECT_EQ(tree(dir_), before);
  EXPECT_TRUE(leftovers(root_).empty());
}

TEST_F(OutputFolderTest, AnExecutionKeepsThePlanAndDropsTheOlderReport) {
  write_old_plan();
  put(dir_ / "baseline_execution.csv", "old baseline execution\n");
  struct stat plan_st {};
  ASSERT_EQ(::stat((dir_ / "trajectory.csv").c_str(), &plan_st), 0);
  const auto before = tree(dir_);
  {
    OutputFolder f(dir_.string(), FolderKind::execution);
    f.carry_files({"execution.csv"});
    f.write("execution.csv", "new execution\n");
    f.commit();
  }
  auto expected = before;
  for (auto it = expected.begin(); it != expected.end();)
    it = it->first.rfind("report", 0) == 0 ? expected.erase(it) : std::next(it);
  expected["execution.csv"] = "new execution\n";
  EXPECT_EQ(tree(dir_), expected);
  struct stat st {};
  ASSERT_EQ(::stat((dir_ / "trajectory.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_ino, plan_st.st_ino) << "the plan's files are linked, not rewritten";
  EXPECT_TRUE(leftovers(root_).empty());
}

TEST_F(OutputFolderTest, TheCurrentFolderIsNotReplaced) {
  write_old_plan();
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_ / "report");
  EXPECT_THROW(OutputFolder(dir_.string(), FolderKind::plan), IoError);
  EXPECT_THROW(OutputFolder(".", FolderKind::report), IoError);
  EXPECT_THROW(check_output({"..", plan_dir_entries(), true, "--out"}), IoError);
  fs::current_path(cwd);
  EXPECT_THROW(OutputFolder("/", FolderKind::plan), IoError);
}

}  // namespace
}  // namespace delta::planning
