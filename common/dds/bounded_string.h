#pragma once
// IDL bounded strings become fixed char arrays in idlc's C types; this fills one, cutting
// what does not fit and always terminating it.
#include <algorithm>
#include <cstring>
#include <string>

namespace comap::dds {

template <std::size_t N>
void copy_bounded(char (&dst)[N], const std::string& src) {
  const std::size_t n = std::min(N - 1, src.size());
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

}  // namespace comap::dds
