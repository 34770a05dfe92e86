// The logs shipped in sim/logs are exactly what comap-sim records from the shipped scenario:
// a changed world, scenario, simulator or wire type without re-recorded logs fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "integration/process.h"
#include "support/scratch_dir.h"

namespace comap::testing_support {
namespace shipped_logs_test {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ShippedLogs, AreReproducibleFromTheScenarioAndSmall) {
  const testing_support::ScratchDir scratch("rerecord");  // removed unless the test failed
  const fs::path out = scratch.path() / "logs";
  const auto [rc, text] = run({bin("comap-sim"), "record", "--scenario",
                               source_path("sim/scenarios/office.yaml"), "--out", out.string()},
                              scratch.file("rerecord.log"));
  ASSERT_EQ(rc, 0) << text;
  std::uintmax_t total = 0;
  int logs = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    ++logs;
    const fs::path shipped = fs::path(source_path("sim/logs")) / e.path().filename();
    ASSERT_TRUE(fs::exists(shipped)) << shipped << " is not shipped";
    EXPECT_TRUE(read_all(shipped) == read_all(e.path()))
        << shipped << " differs from a fresh recording: re-record with "
        << "comap-sim record --scenario sim/scenarios/office.yaml --out sim/logs";
    total += fs::file_size(shipped);
  }
  EXPECT_EQ(logs, 3);
  EXPECT_LT(total, 10u << 20) << "the shipped logs must stay under 10 MB together";
  fs::remove_all(out);
}

}  // namespace shipped_logs_test
}  // namespace comap::testing_support
