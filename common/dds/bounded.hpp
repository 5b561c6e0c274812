#pragma once
// The bounded strings of the IDL contract (`string<N>`, which fastddsgen 2.3.0 maps to Fast DDS's
// fixed_string<N>): read as std::string, and written without fixed_string's silent truncation.
// Free text (messages, labels) is shortened with a visible marker; an id or a name over its
// bound is refused, because a shortened id would be another id (docs/dds.md, "Sizes").

#include <cstddef>
#include <fastrtps/utils/fixed_size_string.hpp>
#include <stdexcept>
#include <string>

namespace delta::dds {

template <std::size_t N>
using Bounded = eprosima::fastrtps::fixed_string<N>;

/// The text of a bounded string.
template <std::size_t N>
std::string str(const Bounded<N>& s) {
  return std::string(s.c_str(), s.size());
}

/// The marker that ends a shortened free text.
inline constexpr const char* kShortenedMarker = " [...]";

/// `s` shortened to at most `n` bytes, cut at a UTF-8 character boundary, ending with " [...]".
std::string shorten(const std::string& s, std::size_t n);

/// Free text for a string<N>: as it is when it fits, else shortened with " [...]" at the end.
template <std::size_t N>
Bounded<N> text(const std::string& s) {
  return Bounded<N>(s.size() <= N ? s : shorten(s, N));
}

/// An id or a name for a string<N>: refused (std::length_error naming `field`) unless it is
/// shorter than N characters. One of N characters is refused too, on writing and on reading
/// (id_problem), since a longer string from another writer arrives cut to N.
template <std::size_t N>
Bounded<N> id(const std::string& s, const std::string& field) {
  if (s.size() >= N)
    throw std::length_error(field + ": " + std::to_string(s.size()) +
                            " characters; allowed: fewer than " + std::to_string(N));
  return Bounded<N>(s);
}

/// "" when a received id or name fits its bound; else the refusal, naming `field`.
template <std::size_t N>
std::string id_problem(const Bounded<N>& s, const std::string& field) {
  if (s.size() < N) return "";
  return field + ": " + std::to_string(s.size()) +
         " characters or more; allowed: fewer than " + std::to_string(N);
}

}  // namespace delta::dds

namespace delta::dds {

/// Sets the bounded free-text field `f` to `s` (shortened with " [...]" when it does not fit).
template <std::size_t N>
void assign_text(Bounded<N>& f, const std::string& s) {
  f = text<N>(s);
}

/// Sets the bounded id or name field `f` to `s`; refuses one that does not fit (see id()).
template <std::size_t N>
void assign_id(Bounded<N>& f, const std::string& s, const std::string& field) {
  f = id<N>(s, field);
}

}  // namespace delta::dds
