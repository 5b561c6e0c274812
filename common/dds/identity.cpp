#include "dds/identity.hpp"

#include <sys/random.h>

#include <cstdio>
#include <stdexcept>

namespace delta::dds {

PeerId participant_peer(const Participant& participant) {
  const auto& prefix = participant.get()->guid().guidPrefix;
  PeerId p{};
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = prefix.value[i];
  return p;
}

std::string peer_hex(const PeerId& peer) {
  std::string out;
  char buf[3];
  for (unsigned char b : peer) {
    std::snprintf(buf, sizeof buf, "%02x", b);
    out += buf;
  }
  return out;
}

std::string bound_client_id(const Participant& participant, const std::string& label) {
  unsigned char bytes[16];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) throw std::runtime_error("client id: getrandom() failed");
    got += static_cast<std::size_t>(n);
  }
  std::string random;
  char buf[3];
  for (unsigned char b : bytes) {
    std::snprintf(buf, sizeof buf, "%02x", b);
    random += buf;
  }
  return label + "#" + peer_hex(participant_peer(participant)) + "#" + random;
}

std::string client_id_problem(const std::string& client_id, const PeerId& sender) {
  const std::string expected = "expected '<label>#" + peer_hex(sender) + "#<32 hex digits>'";
  const auto last = client_id.rfind('#');
  if (last == std::string::npos || last == 0) return "not a bound client id; " + expected;
  const auto first = client_id.rfind('#', last - 1);
  if (first == std::string::npos) return "not a bound client id; " + expected;
  const std::string prefix = client_id.substr(first + 1, last - first - 1);
  const std::string random = client_id.substr(last + 1);
  auto hex = [](const std::string& s) {
    return s.find_first_not_of("0123456789abcdef") == std::string::npos;
  };
  if (random.size() != 32 || !hex(random))
    return "its random part is not 32 hex digits; " + expected;
  if (prefix != peer_hex(sender)) {
    return "it is bound to participant " + prefix + ", but participant " + peer_hex(sender) +
           " wrote it; " + expected;
  }
  return {};
}

}  // namespace delta::dds
