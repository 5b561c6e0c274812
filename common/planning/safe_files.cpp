#include "planning/safe_files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>  // renameat2 (glibc >= 2.28)
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>
#include <utility>

#include "planning/plan_io.hpp"

namespace delta::planning {
namespace {

namespace fs = std::filesystem;

std::string errno_text(int e = errno) {
  return std::strerror(e);
}

bool lstat_path(const std::string& p, struct stat& st) {
  return ::lstat(p.c_str(), &st) == 0;
}

/// Closes a file descriptor when it goes out of scope.
struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
};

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

bool is_temp_name(const std::string& name) {
  return name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos;
}

/// The folder as an absolute path without "." or ".." and without a trailing separator.
fs::path normal_absolute(const std::string& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

/// Refuses "/" and a folder that is the current folder or holds it (it is replaced whole).
void refuse_cwd(const std::string& dir, const fs::path& abs, const std::string& flag) {
  if (abs == abs.root_path() || abs.filename().empty())
    throw IoError(flag + " " + dir + ": cannot replace the root folder");
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (ec) return;
  const std::string a = abs.string(), c = cwd.string();
  if (c == a || (c.size() > a.size() && c.compare(0, a.size(), a) == 0 && c[a.size()] == '/'))
    throw IoError(flag + " " + dir +
                  ": is the current folder or holds it, and an output folder is replaced whole; "
                  "name it from outside (e.g. from its parent)");
}

bool has_suffix(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// May an existing folder of `kind` hold this entry? (symlinks never)
bool entry_allowed(FolderKind kind, const std::string& name, mode_t mode) {
  if (S_ISLNK(mode)) return false;
  if (kind == FolderKind::execution) return S_ISREG(mode) || (S_ISDIR(mode) && name == "report");
  if (kind == FolderKind::report)
    return S_ISREG(mode) ? (name == "report.md" || has_suffix(name, ".png"))
                         : S_ISDIR(mode) && name == "gnuplot";
  for (const std::string& e : folder_entries(kind))
    if (e == name + "/" ? S_ISDIR(mode) : e == name && S_ISREG(mode)) return true;
  return false;
}

std::string kind_text(FolderKind kind) {
  switch (kind) {
    case FolderKind::plan:
      return "a plan folder holds only " +
             [] {
               std::string s;
               for (const std::string& e : folder_entries(FolderKind::plan))
                 s += (s.empty() ? "" : ", ") + e;
               return s;
             }() +
             "; plan --out replaces the folder whole: name a new or empty folder, or a plan "
             "folder";
    case FolderKind::execution:
      return "execute --out keeps the folder's files and replaces the folder whole: name a new "
             "folder or one of files only (a plan folder)";
    case FolderKind::report:
      return "a report folder holds only report.md, *.png and gnuplot/; report --out replaces the "
             "folder whole: name a new or empty folder, or a report folder";
  }
  return "";
}

/// The entries of an open folder (name, lstat mode); temporaries of an interrupted write skipped.
std::vector<std::pair<std::string, mode_t>> list_entries(int dir_fd, const std::string& shown) {
  const int fd = ::openat(dir_fd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  DIR* d = fd >= 0 ? ::fdopendir(fd) : nullptr;
  if (!d) {
    if (fd >= 0) ::close(fd);
    throw IoError("cannot list '" + shown + "': " + errno_text());
  }
  std::vector<std::pair<std::string, mode_t>> out;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == ".." || is_temp_name(name)) continue;
    struct stat st {};
    if (::fstatat(dir_fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) continue;  // just gone
    out.emplace_back(name, st.st_mode);
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

/// Refuses an entry the kind may not hold (the old folder is about to be replaced).
void check_entries(FolderKind kind, int dir_fd, const std::string& dir, const std::string& flag) {
  for (const auto& [name, mode] : list_entries(dir_fd, dir)) {
    const std::string p = (fs::path(dir) / name).string();
    if (S_ISLNK(mode))
      throw IoError(flag + " " + dir + ": '" + p + "' is a symlink; refusing to replace it");
    if (!entry_allowed(kind, name, mode))
      throw IoError(flag + " " + dir + ": '" + p + "' is not part of its output (" +
                    kind_text(kind) + ")");
  }
}

/// Opens a folder by its absolute path, one component at a time with O_NOFOLLOW, creating the
/// missing ones when `create`. Returns an O_PATH descriptor. Throws IoError.
int open_folder(const fs::path& abs, bool create, const std::string& flag) {
  int fd = ::open("/", O_PATH | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw IoError("cannot open '/': " + errno_text());
  fs::path so_far = "/";
  for (const fs::path& part : abs.relative_path()) {
    so_far /= part;
    const std::string c = part.string();
    struct stat st {};
    if (::fstatat(fd, c.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
      if (errno != ENOENT || !create) {
        const std::string why = errno_text();
        ::close(fd);
        throw IoError(flag + ": cannot open '" + so_far.string() + "': " + why);
      }
      if (::mkdirat(fd, c.c_str(), 0777) != 0 && errno != EEXIST) {
        const std::string why = errno_text();
        ::close(fd);
        throw IoError(flag + ": cannot create '" + so_far.string() + "': " + why);
      }
    }
    const int next = ::openat(fd, c.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    const int e = errno;
    ::close(fd);
    if (next < 0) {
      if (::lstat(so_far.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
        throw IoError(flag + ": '" + so_far.string() +
                      "' is a symlink; refusing to write through it (name the real folder)");
      throw IoError(flag + ": cannot open '" + so_far.string() + "' as a folder: " + errno_text(e));
    }
    fd = next;
  }
  return fd;
}

/// Writes all of `text` to fd, fsyncs and closes it; false with errno on a failure.
bool write_all(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      const int e = errno;
      ::close(fd);
      errno = e;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return false;
  }
  return ::close(fd) == 0;
}

/// Removes `name` in dir_fd and everything under it, never following a symlink. Best effort.
void remove_tree(int dir_fd, const std::string& name) {
  struct stat st {};
  if (::fstatat(dir_fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return;
  if (!S_ISDIR(st.st_mode)) {
    ::unlinkat(dir_fd, name.c_str(), 0);
    return;
  }
  const int fd = ::openat(dir_fd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) {
    std::vector<std::string> names;
    if (DIR* d = ::fdopendir(::dup(fd))) {
      while (const dirent* e = ::readdir(d))
        if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0)
          names.emplace_back(e->d_name);
      ::closedir(d);
    }
    for (const std::string& n : names) remove_tree(fd, n);
    ::close(fd);
  }
  ::unlinkat(dir_fd, name.c_str(), AT_REMOVEDIR);
}

/// Copies a regular file between folders (where a hard link is not allowed).
bool copy_file_at(int from_dir, int to_dir, const std::string& name) {
  const int in = ::openat(from_dir, name.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (in < 0) return false;
  std::string text;
  char buf[65536];
  ssize_t n;
  while ((n = ::read(in, buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR))
    if (n > 0) text.append(buf, static_cast<std::size_t>(n));
  const int e = errno;
  ::close(in);
  if (n < 0) {
    errno = e;
    return false;
  }
  const int out =
      ::openat(to_dir, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  return out >= 0 && write_all(out, text);
}

}  // namespace

std::vector<std::string> folder_entries(FolderKind kind) {
  switch (kind) {
    case FolderKind::plan:
      return {"plan.yaml",       "plan.json",  "trajectory.csv", "baseline.csv",
              "convergence.csv", "pareto.csv", "execution.csv",  "baseline_execution.csv",
              "report/"};
    case FolderKind::execution:
      return {"report/"};
    case FolderKind::report:
      return {"report.md", "gnuplot/"};
  }
  return {};
}

void check_output(const OutputCheck& c) {
  if (c.dir.empty()) throw IoError(c.flag + ": got an empty folder name");
  refuse_symlinks(c.dir, c.flag);
  const fs::path abs = normal_absolute(c.dir);
  refuse_cwd(c.dir, abs, c.flag);
  struct stat st {};
  fs::path probe_in;
  if (lstat_path(abs.string(), st)) {
    if (!S_ISDIR(st.st_mode)) throw IoError(c.flag + " " + c.dir + ": exists and is not a folder");
    for (const std::string& f : c.files) {  // the results this command writes, in order
      const std::string p = (fs::path(c.dir) / f).string();
      struct stat fst {};
      if (!lstat_path(p, fst)) continue;
      if (S_ISLNK(fst.st_mode))
        throw IoError(c.flag + " " + c.dir + ": '" + p + "' is a symlink; refusing to replace it");
      if (!c.force)
        throw IoError(c.flag + " " + c.dir + ": '" + p +
                      "' exists; add --force to replace it, or choose another folder");
    }
    const Fd dir_fd(::open(abs.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (dir_fd.fd < 0)
      throw IoError(c.flag + " " + c.dir + ": cannot open it (" + errno_text() + ")");
    check_entries(c.kind, dir_fd.fd, c.dir, c.flag);
    if (!c.force && c.kind != FolderKind::execution)  // it holds a result: replaced only on --force
      for (const auto& [name, mode] : list_entries(dir_fd.fd, c.dir))
        throw IoError(c.flag + " " + c.dir + ": '" + (fs::path(c.dir) / name).string() +
                      "' exists; add --force to replace it, or choose another folder");
    probe_in = abs.parent_path();  // the staging folder goes beside it
  } else {
    // Does not exist: its nearest existing ancestor must be a writable folder.
    probe_in = abs.parent_path();
    while (probe_in != probe_in.root_path() && !lstat_path(probe_in.string(), st))
      probe_in = probe_in.parent_path();
    if (!lstat_path(probe_in.string(), st) || !S_ISDIR(st.st_mode))
      throw IoError(c.flag + " " + c.dir + ": cannot create it ('" + probe_in.string() +
                    "' is not a folder)");
  }
  // Writable? A probe folder, created and removed at once (access() says yes to root anywhere).
  const std::string probe = (probe_in / temp_name("probe")).string();
  if (::mkdir(probe.c_str(), 0700) != 0)
    throw IoError(c.flag + " " + c.dir + ": cannot create it in '" + probe_in.string() + "' (" +
                  errno_text() + ")");
  ::rmdir(probe.c_str());
}

OutputFolder::OutputFolder(const std::string& dir, FolderKind kind, std::string flag)
    : flag_(std::move(flag)), kind_(kind) {
  if (dir.empty()) throw IoError(flag_ + ": got an empty folder name");
  const fs::path abs = normal_absolute(dir);
  refuse_cwd(dir, abs, flag_);
  dir_ = abs.string();
  name_ = abs.filename().string();
  parent_fd_ = open_folder(abs.parent_path(), true, flag_ + " " + dir);
  const auto fail = [&](const std::string& message) {
    ::close(parent_fd_);
    throw IoError(message);
  };
  struct stat st {};
  if (::fstatat(parent_fd_, name_.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0) {
    if (S_ISLNK(st.st_mode))
      fail(flag_ + " " + dir + ": '" + dir_ +
           "' is a symlink; refusing to write through it (name the real folder)");
    if (!S_ISDIR(st.st_mode)) fail(flag_ + " " + dir + ": exists and is not a folder");
  }
  staging_name_ = temp_name(name_);
  if (::mkdirat(parent_fd_, staging_name_.c_str(), 0700) != 0)
    fail(flag_ + " " + dir + ": cannot create a folder in '" + abs.parent_path().string() +
         "': " + errno_text());
  staging_ = (abs.parent_path() / staging_name_).string();
  stage_fd_ =
      ::openat(parent_fd_, staging_name_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (stage_fd_ < 0) {
    const std::string why = errno_text();
    ::unlinkat(parent_fd_, staging_name_.c_str(), AT_REMOVEDIR);
    fail("cannot open '" + staging_ + "': " + why);
  }
}

OutputFolder::~OutputFolder() {
  if (stage_fd_ >= 0) ::close(stage_fd_);
  if (!committed_) remove_tree(parent_fd_, staging_name_);
  ::close(parent_fd_);
}

void OutputFolder::write(const std::string& name, const std::string& text) {
  const std::string final_path = (fs::path(dir_) / name).string();
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw IoError("cannot write '" + final_path + "': not a file name");
  const int fd =
      ::openat(stage_fd_, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0 || !write_all(fd, text))
    throw IoError("error writing '" + final_path + "': " + errno_text());
}

void OutputFolder::carry_files(const std::vector<std::string>& replaced) {
  const int old =
      ::openat(parent_fd_, name_.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (old < 0) {
    if (errno == ENOENT) return;
    throw IoError("cannot open '" + dir_ + "': " + errno_text());
  }
  const Fd old_fd(old);
  for (const auto& [name, mode] : list_entries(old, dir_)) {
    const std::string p = (fs::path(dir_) / name).string();
    if (std::find(replaced.begin(), replaced.end(), name) != replaced.end()) continue;
    if (S_ISDIR(mode) && name == "report") continue;  // drawn from the older data
    if (!S_ISREG(mode))
      throw IoError(flag_ + " " + dir_ + ": '" + p + "' is not a regular file (" +
                    kind_text(FolderKind::execution) + ")");
    if (::linkat(old, name.c_str(), stage_fd_, name.c_str(), 0) == 0) continue;
    if ((errno != EPERM && errno != EXDEV && errno != EMLINK) ||
        !copy_file_at(old, stage_fd_, name))
      throw IoError(flag_ + " " + dir_ + ": cannot keep '" + p + "': " + errno_text());
  }
}

void OutputFolder::commit() {
  // The old folder, checked again just before it goes: a real folder of entries of the kind.
  struct stat old_st {};
  const bool had_old = ::fstatat(parent_fd_, name_.c_str(), &old_st, AT_SYMLINK_NOFOLLOW) == 0;
  if (had_old) {
    if (S_ISLNK(old_st.st_mode))
      throw IoError(flag_ + " " + dir_ + ": '" + dir_ +
                    "' is a symlink; refusing to write through it (name the real folder)");
    if (!S_ISDIR(old_st.st_mode))
      throw IoError(flag_ + " " + dir_ + ": exists and is not a folder");
    const Fd old_fd(
        ::openat(parent_fd_, name_.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (old_fd.fd < 0) throw IoError("cannot open '" + dir_ + "': " + errno_text());
    check_entries(kind_, old_fd.fd, dir_, flag_);
  }
  mode_t mode = old_st.st_mode & 07777;
  if (!had_old) {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0777 & ~mask;
  }
  if (::fchmod(stage_fd_, mode) != 0 || ::fsync(stage_fd_) != 0)
    throw IoError("cannot finish '" + staging_ + "': " + errno_text());
  swap_in(had_old);
  committed_ = true;
  const Fd parent(::openat(parent_fd_, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (parent.fd >= 0) ::fsync(parent.fd);               // the swap itself on disk
  if (had_old) remove_tree(parent_fd_, staging_name_);  // now the old version
}

void OutputFolder::swap_in(bool had_old) {
  const char* stage = staging_name_.c_str();
  const char* name = name_.c_str();
  const unsigned flags = had_old ? RENAME_EXCHANGE : RENAME_NOREPLACE;
  if (::renameat2(parent_fd_, stage, parent_fd_, name, flags) == 0) return;
  const int e = errno;
  if (!had_old || e != EINVAL)
    throw IoError("cannot " + std::string(had_old ? "replace '" : "create '") + dir_ +
                  "': " + errno_text(e) + " (the old folder is untouched)");
  // A filesystem without RENAME_EXCHANGE: the old folder aside, the new one in, the old one
  // back if that fails (two renames in one folder; not atomic across a crash between them).
  const std::string aside = temp_name(name_ + ".old");
  if (::renameat(parent_fd_, name, parent_fd_, aside.c_str()) != 0)
    throw IoError("cannot replace '" + dir_ + "': " + errno_text() +
                  " (the old folder is untouched)");
  if (::renameat2(parent_fd_, stage, parent_fd_, name, RENAME_NOREPLACE) != 0) {
    const std::string why = errno_text();
    ::renameat(parent_fd_, aside.c_str(), parent_fd_, name);
    throw IoError("cannot replace '" + dir_ + "': " + why + " (the old folder is untouched)");
  }
  ::renameat(parent_fd_, aside.c_str(), parent_fd_, stage);  // removed as the old version
}

void write_file_safely(const std::string& path, const std::string& text) {
  const fs::path p(path);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  refuse_symlinks(dir, "output folder");
  const Fd dir_fd(::open(dir.c_str(), O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
  if (dir_fd.fd < 0) throw IoError("cannot write '" + path + "': " + errno_text());
  const std::string name = p.filename().string();
  const std::string tmp = temp_name(name);
  const int fd =
      ::openat(dir_fd.fd, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError("cannot write '" + path + "': " + errno_text());
  if (!write_all(fd, text)) {
    const std::string why = errno_text();
    ::unlinkat(dir_fd.fd, tmp.c_str(), 0);
    throw IoError("error writing '" + path + "': " + why);
  }
  struct stat st {};
  if (::fstatat(dir_fd.fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(st.st_mode)) {
    ::unlinkat(dir_fd.fd, tmp.c_str(), 0);
    throw IoError("cannot replace '" + path + "': it is a folder");
  }
  // rename replaces a symlink at the name itself, never its target.
  if (::renameat(dir_fd.fd, tmp.c_str(), dir_fd.fd, name.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlinkat(dir_fd.fd, tmp.c_str(), 0);
    throw IoError("cannot replace '" + path + "': " + why);
  }
}

}  // namespace delta::planning
