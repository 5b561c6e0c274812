#pragma once
// Shared by the libFuzzer harnesses: the input as a file (the parsers under test read paths, as
// deltactl does), and the one way a harness reports an unexpected outcome.

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace delta::fuzz {

/// The bytes as a regular file without a name on disk (memfd): /proc/self/fd/N until destroyed.
class InputFile {
 public:
  InputFile(const std::uint8_t* data, std::size_t size) {
    fd_ = ::memfd_create("delta-fuzz", 0);
    if (fd_ < 0) std::abort();
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  ~InputFile() { ::close(fd_); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

/// An outcome the entry point's contract does not allow: a finding.
[[noreturn]] inline void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "FINDING: %s: %s\n", what, detail.c_str());
  std::abort();
}

/// A rejection must say what is wrong: an empty message is a finding.
inline void require_message(const std::exception& e, const char* where) {
  if (std::string(e.what()).empty()) finding(where, "an error without a message");
}

}  // namespace delta::fuzz
