#pragma once
// The one time type of comap: nanoseconds since the Unix epoch, stamped at measurement.
#include <chrono>
#include <cstdint>

namespace comap {

using Clock = std::chrono::system_clock;
using Stamp = std::chrono::time_point<Clock, std::chrono::nanoseconds>;

inline std::int64_t to_nanoseconds(Stamp stamp) { return stamp.time_since_epoch().count(); }
inline Stamp from_nanoseconds(std::int64_t ns) { return Stamp(std::chrono::nanoseconds(ns)); }
inline Stamp now() { return std::chrono::time_point_cast<std::chrono::nanoseconds>(Clock::now()); }

}  // namespace comap
