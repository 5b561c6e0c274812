#pragma once
// Safe output files for every command that writes (plan --out, execute --out, report --out):
// the target folder is checked before any work starts (so a bad --out is said before planning),
// nothing is ever written through a symlink, an existing result is replaced only when the caller
// allows it (--force), and every file is written to a temporary name in the target folder, then
// renamed over the old one: a failed write leaves the old files intact.

#include <string>
#include <utility>
#include <vector>

namespace delta::planning {

/// What an output folder may already hold.
struct OutputCheck {
  std::string dir;                 ///< the folder [path]
  std::vector<std::string> files;  ///< the names this command writes there
  bool force = false;              ///< replace existing files of those names
  std::string flag = "--out";      ///< the flag that named the folder (for messages)
};

/// Checks (without writing anything but a probe file, removed at once) that `c.dir` can take the
/// files: the folder and every path on the way are not symlinks, it is a folder or can be created,
/// it is writable, and none of the files exists unless c.force (none may be a symlink or a
/// folder). Throws IoError naming the flag, the path and what to do.
void check_output(const OutputCheck& c);

/// A set of files written together into one folder: stage() writes each to a temporary name
/// (O_EXCL | O_NOFOLLOW) in the folder; commit() renames them all over the final names. If any
/// stage fails, the temporaries are removed and the old files are untouched. The destructor
/// removes temporaries that were not committed.
class OutputFiles {
 public:
  /// Creates `dir` (and parents) if needed and `create`, else requires it; refuses a symlinked
  /// folder. Throws IoError.
  explicit OutputFiles(std::string dir, bool create = true);
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  /// Writes `text` to a temporary file standing for dir/name. Throws IoError.
  void stage(const std::string& name, const std::string& text);
  /// Renames every staged file to its name (a symlink in the way is replaced, never followed).
  void commit();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> staged_;  // (temporary path, final path)
};

/// Writes one file safely (an OutputFiles of one) into an existing folder. Throws IoError.
void write_file_safely(const std::string& path, const std::string& text);

}  // namespace delta::planning
