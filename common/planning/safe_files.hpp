#pragma once
// Safe output folders for every command that writes (plan --out, execute --out, report --out):
// the target folder is checked before any work starts (so a bad --out is said before planning),
// nothing is ever written through a symlink, an existing result is replaced only when the caller
// allows it (--force), and a folder is written whole or not at all: its complete new version is
// built in a staging folder beside it (same parent, so same filesystem), then swapped in with one
// atomic rename (renameat2 RENAME_EXCHANGE over an existing folder, RENAME_NOREPLACE for a new
// one), then the old version is removed. A failure before the swap leaves the old folder as it
// was and removes the staging folder (docs/design.md, "Output folders").

#include <string>
#include <vector>

namespace delta::planning {

/// What an output folder holds, which says what an existing one may hold and what of it the new
/// version keeps.
enum class FolderKind {
  /// plan --out: the plan files, pareto.csv, the execution files and report/ (all of them
  /// describe one plan); the new version keeps nothing of the old.
  plan,
  /// execute --out: any regular file and report/; the new version keeps every regular file it
  /// does not replace (hard-linked) and drops report/ (drawn from the older data).
  execution,
  /// report --out: report.md, *.png and gnuplot/; the new version keeps nothing of the old.
  report,
};

/// The entries a folder of `kind` may hold besides its own ("report/" = the folder report);
/// execution: the names it writes itself are the caller's (any regular file may stay).
std::vector<std::string> folder_entries(FolderKind kind);

/// What an output folder may already hold.
struct OutputCheck {
  std::string dir;                 ///< the folder [path]
  std::vector<std::string> files;  ///< the names this command writes there
  bool force = false;              ///< replace an existing result
  std::string flag = "--out";      ///< the flag that named the folder (for messages)
  FolderKind kind = FolderKind::plan;
};

/// Checks (without writing anything but a probe folder, removed at once) that `c.dir` can take
/// the output: no component of the path is a symlink, it is a folder or can be created, it is not
/// the current folder nor holds it, its parent is writable, and an existing folder holds only
/// entries of c.kind (no symlink), none of them a result (c.files; plan and report: any entry of
/// the kind) unless c.force. Throws IoError naming the flag, the path and what to do.
void check_output(const OutputCheck& c);

/// The new version of one output folder, built beside it and swapped in whole by commit().
/// Every path component is opened with O_NOFOLLOW (missing parents are created so); the staging
/// folder (`.NAME.tmp-PID-N`, mode 0700 until the commit) takes the old folder's mode. The
/// destructor removes the staging folder when commit() did not run or failed.
class OutputFolder {
 public:
  /// Opens (creating if needed) the parent of `dir` and creates the staging folder. Throws IoError.
  OutputFolder(const std::string& dir, FolderKind kind, std::string flag = "output folder");
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The final folder (absolute).
  const std::string& dir() const { return dir_; }
  /// The staging folder (absolute): writers that take a path (figures, gnuplot) write here.
  const std::string& staging() const { return staging_; }

  /// Writes `text` to staging()/name (created exclusively, never through a symlink, fsync'd).
  void write(const std::string& name, const std::string& text);
  /// Execution folders: links every regular file of the old folder into the staging folder (a
  /// copy where a link is not allowed), except the names in `replaced`; report/ is left out; any
  /// other entry is refused (IoError). No old folder: nothing.
  void carry_files(const std::vector<std::string>& replaced);
  /// Checks the old folder again (entries of the kind only, still a real folder), gives the
  /// staging folder the old one's mode, and swaps it in atomically; then removes the old version
  /// (never following a symlink). Throws IoError before the swap, the old folder untouched.
  void commit();

 private:
  void swap_in(bool had_old);

  std::string dir_, name_, staging_name_, staging_, flag_;
  FolderKind kind_;
  int parent_fd_ = -1;  // O_PATH, the parent folder
  int stage_fd_ = -1;   // the staging folder
  bool committed_ = false;
};

/// Writes one file safely into an existing folder: to a temporary name there (O_EXCL |
/// O_NOFOLLOW), fsync'd, then renamed over `path`; a failed write leaves the old file and no
/// temporary. Throws IoError.
void write_file_safely(const std::string& path, const std::string& text);

}  // namespace delta::planning
