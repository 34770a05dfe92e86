#pragma once
// The angle constants every part uses (one definition, so files compiled in one batch agree).
namespace comap::geometry {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;  // one degree in radians

}  // namespace comap::geometry
