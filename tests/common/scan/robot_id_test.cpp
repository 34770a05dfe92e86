#include "scan/robot_id.h"

#include <gtest/gtest.h>

#include <string>

namespace comap::scan {
namespace robot_id_test {

TEST(RobotId, WellFormedIsOneToMaxOfLettersDigitsUnderscoreDotDash) {
  EXPECT_TRUE(is_well_formed_robot_id("slave_1"));
  EXPECT_TRUE(is_well_formed_robot_id("R2-D2.v3"));
  EXPECT_TRUE(is_well_formed_robot_id("a"));
  EXPECT_TRUE(is_well_formed_robot_id(std::string(kMaxRobotIdLength, 'x')));
  EXPECT_FALSE(is_well_formed_robot_id(std::string(kMaxRobotIdLength + 1, 'x')));
  EXPECT_TRUE(is_well_formed_robot_id("abcd", 4));
  EXPECT_FALSE(is_well_formed_robot_id("abcde", 4));
  EXPECT_FALSE(is_well_formed_robot_id(""));
  for (const char* bad : {"slave 1", "slave\n1", "slave/1", "sl\xC3\xA4ve", "a:b", "a\\b"})
    EXPECT_FALSE(is_well_formed_robot_id(bad)) << bad;
}

}  // namespace robot_id_test
}  // namespace comap::scan
