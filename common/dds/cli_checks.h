#pragma once
// Checks for numeric flags. CLI11's own Range, PositiveNumber and NonNegativeNumber compare
// with < and >, which NaN fails both ways: "--voxel-size nan" would pass them. These reject
// NaN and infinities first, with the flag's name in CLI11's error, then check the range.
// (In comap_dds because that is where CLI11 may be used; nothing here is DDS.)
#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace comap::cli {

// A finite number in [min, max].
inline CLI::Validator finite_range(double min, double max) {
  std::ostringstream name;
  name << "FINITE in [" << min << " - " << max << "]";
  return {[min, max](std::string& input) -> std::string {
            long double value = 0;
            if (!CLI::detail::lexical_cast(input, value)) return "'" + input + "' is not a number";
            if (!std::isfinite(value)) return "'" + input + "' is not a finite number";
            if (value < min || value > max)
              return "'" + input + "' is not in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]";
            return {};
          },
          name.str(), name.str()};
}

// A finite number > 0.
inline CLI::Validator finite_positive() {
  return finite_range(std::numeric_limits<double>::min(), std::numeric_limits<double>::max())
      .description("FINITE POSITIVE");
}

// A finite number >= 0.
inline CLI::Validator finite_non_negative() {
  return finite_range(0.0, std::numeric_limits<double>::max()).description("FINITE NONNEGATIVE");
}

}  // namespace comap::cli
