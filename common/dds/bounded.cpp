
#include <cstring>

#include "dds/bounded.hpp"

namespace delta::dds {

std::string shorten(const std::string& s, std::size_t n) {
  if (s.size() <= n) return s;
  const std::size_t marker = std::strlen(kShortenedMarker);
  if (n < marker) return std::string(kShortenedMarker).substr(0, n);
  std::size_t keep = n - marker;
  // Never end inside a UTF-8 sequence: step back over continuation bytes (10xxxxxx).
  while (keep > 0 && (static_cast<unsigned char>(s[keep]) & 0xC0u) == 0x80u) --keep;
  return s.substr(0, keep) + kShortenedMarker;
}

}  // namespace delta::dds
