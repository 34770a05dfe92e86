#pragma once
// What a robot id may be: the key of the scan store, of the fleet config and of every log
// line and counter that names a robot, so it is checked by the same rule everywhere.
#include <cstddef>
#include <string_view>

namespace comap::scan {

// The longest robot id the master accepts by default.
inline constexpr std::size_t kMaxRobotIdLength = 64;

// 1..max_length characters, each of [A-Za-z0-9_.-] (ASCII only: an id is printable, one
// word, safe in a file name and in a log line as it is).
bool is_well_formed_robot_id(std::string_view id, std::size_t max_length = kMaxRobotIdLength);

}  // namespace comap::scan
