// Every binary answers --help with its own usage: exit 0, its own name, its own flags.
#include <gtest/gtest.h>

#include "integration/process.h"

namespace comap::testing_support {
namespace help_test {

struct HelpCase {
  const char* binary;
  const char* flag;  // one flag its usage must list
};

class Help : public ::testing::TestWithParam<HelpCase> {};

TEST_P(Help, PrintsTheBinarysOwnUsage) {
  const HelpCase c = GetParam();
  const std::string log = ::testing::TempDir() + "/help-" + c.binary + ".log";
  const auto [rc, out] = run({bin(c.binary), "--help"}, log);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find(std::string(c.binary) + ":"), std::string::npos) << out;
  EXPECT_NE(out.find(c.flag), std::string::npos) << out;
}

INSTANTIATE_TEST_SUITE_P(EveryBinary, Help,
                         ::testing::Values(HelpCase{"comap-master", "--stereo-topic"},
                                           HelpCase{"comap-slave", "--replay"},
                                           HelpCase{"comap-query", "stats"},
                                           HelpCase{"comap-sim", "stereo-camera"},
                                           HelpCase{"comap-bench", "--skip-micro"},
                                           HelpCase{"comap-stuck-reader", "--topic"}),
                         [](const auto& info) {
                           std::string name = info.param.binary;
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

}  // namespace help_test
}  // namespace comap::testing_support
