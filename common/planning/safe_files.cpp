#include "planning/safe_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include "planning/plan_io.hpp"

namespace delta::planning {
namespace {

namespace fs = std::filesystem;

std::string errno_text() {
  return std::strerror(errno);
}

bool lstat_path(const std::string& p, struct stat& st) {
  return ::lstat(p.c_str(), &st) == 0;
}

/// Refuses a symlink on the way to `dir` (each existing prefix of the path as written).
void refuse_symlinks(const std::string& dir, const std::string& flag) {
  fs::path so_far;
  for (const fs::path& part : fs::path(dir)) {
    so_far /= part;
    struct stat st {};
    if (!lstat_path(so_far.string(), st)) return;  // the rest does not exist yet
    if (S_ISLNK(st.st_mode))
      throw IoError(flag + " " + dir + ": '" + so_far.string() +
                    "' is a symlink; refusing to write through it (name the real folder)");
  }
}

std::string temp_name(const std::string& final_name) {
  static std::mt19937_64 rng{std::random_device{}()};
  return "." + final_name + ".tmp-" + std::to_string(::getpid()) + "-" +
         std::to_string(rng() % 1000000000);
}

}  // namespace

void check_output(const OutputCheck& c) {
  if (c.dir.empty()) throw IoError(c.flag + ": got an empty folder name");
  refuse_symlinks(c.dir, c.flag);
  struct stat st {};
  if (lstat_path(c.dir, st)) {
    if (!S_ISDIR(st.st_mode)) throw IoError(c.flag + " " + c.dir + ": exists and is not a folder");
    for (const std::string& f : c.files) {
      const std::string p = (fs::path(c.dir) / f).string();
      struct stat fst {};
      if (!lstat_path(p, fst)) continue;
      if (S_ISLNK(fst.st_mode))
        throw IoError(c.flag + " " + c.dir + ": '" + p + "' is a symlink; refusing to replace it");
      if (S_ISDIR(fst.st_mode) && f.find('/') == std::string::npos && f != "report")
        throw IoError(c.flag + " " + c.dir + ": '" + p + "' is a folder");
      if (!c.force)
        throw IoError(c.flag + " " + c.dir + ": '" + p +
                      "' exists; add --force to replace it, or choose another folder");
    }
    // Writable? A probe file, created exclusively and removed at once.
    const std::string probe = (fs::path(c.dir) / temp_name("probe")).string();
    const int fd =
        ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0) throw IoError(c.flag + " " + c.dir + ": cannot write there (" + errno_text() + ")");
    ::close(fd);
    ::unlink(probe.c_str());
    return;
  }
  // Does not exist: its nearest existing ancestor must be a writable folder.
  fs::path parent = fs::path(c.dir).parent_path();
  while (!parent.empty() && !lstat_path(parent.string(), st)) parent = parent.parent_path();
  const std::string ancestor = parent.empty() ? "." : parent.string();
  if (!lstat_path(ancestor, st) || !S_ISDIR(st.st_mode))
    throw IoError(c.flag + " " + c.dir + ": cannot create it ('" + ancestor + "' is not a folder)");
  // Writable? A probe folder, created and removed at once (access() says yes to root anywhere).
  const std::string probe = (fs::path(ancestor) / temp_name("probe")).string();
  if (::mkdir(probe.c_str(), 0700) != 0)
    throw IoError(c.flag + " " + c.dir + ": cannot create it in '" + ancestor + "' (" +
                  errno_text() + ")");
  ::rmdir(probe.c_str());
}

OutputFiles::OutputFiles(std::string dir, bool create) : dir_(std::move(dir)) {
  refuse_symlinks(dir_, "output folder");
  std::error_code ec;
  if (create) fs::create_directories(dir_, ec);
  struct stat st {};
  if (ec || !lstat_path(dir_, st) || !S_ISDIR(st.st_mode))
    throw IoError("cannot create folder '" + dir_ + "'" + (ec ? ": " + ec.message() : ""));
}

OutputFiles::~OutputFiles() {
  for (const auto& [tmp, final_path] : staged_) ::unlink(tmp.c_str());
}

void OutputFiles::stage(const std::string& name, const std::string& text) {
  const std::string final_path = (fs::path(dir_) / name).string();
  const std::string tmp = (fs::path(dir_) / temp_name(name)).string();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("cannot write '" + final_path + "': " + errno_text());
  staged_.emplace_back(tmp, final_path);
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = errno_text();
      ::close(fd);
      throw IoError("error writing '" + final_path + "': " + why);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw IoError("error writing '" + final_path + "': " + errno_text());
}

void OutputFiles::commit() {
  for (std::size_t i = 0; i < staged_.size(); ++i) {
    const auto& [tmp, final_path] = staged_[i];
    if (::rename(tmp.c_str(), final_path.c_str()) != 0) {
      const std::string why = errno_text();
      staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));
      throw IoError("cannot replace '" + final_path + "': " + why);
    }
  }
  staged_.clear();
}

void write_file_safely(const std::string& path, const std::string& text) {
  const fs::path p(path);
  OutputFiles out(p.has_parent_path() ? p.parent_path().string() : ".", false);
  out.stage(p.filename().string(), text);
  out.commit();
}

}  // namespace delta::planning
