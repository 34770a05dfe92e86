#include "dds/matching.h"

#include <gtest/gtest.h>

#include <cstring>
#include <thread>
#include <vector>

namespace comap::dds {
namespace matching_test {

dds_guid_t guid(unsigned char tag) {
  dds_guid_t g{};
  std::memset(g.v, tag, sizeof g.v);
  return g;
}

bool same(const dds_guid_t& a, const dds_guid_t& b) {
  return std::memcmp(a.v, b.v, sizeof a.v) == 0;
}

TEST(HeldUntilMatched, ReleasesEachSampleOnceItsParticipantIsReachedInHeldOrder) {
  HeldUntilMatched<int> held(std::chrono::hours(1), 8);
  held.hold(1, guid(1));
  held.hold(2, guid(2));
  held.hold(3, guid(1));
  std::vector<int> released;
  const auto release = [&](int v) { released.push_back(v); };
  held.release_matched([](const dds_guid_t&) { return false; }, release);
  EXPECT_TRUE(released.empty());
  held.release_matched([](const dds_guid_t& p) { return same(p, guid(1)); }, release);
  EXPECT_EQ(released, (std::vector<int>{1, 3}));
  held.release_matched([](const dds_guid_t&) { return true; }, release);
  EXPECT_EQ(released, (std::vector<int>{1, 3, 2}));
  EXPECT_TRUE(held.empty());
}

TEST(HeldUntilMatched, ASampleWhoseWaitIsOverGoesAnyway) {
  HeldUntilMatched<int> held(std::chrono::milliseconds(1), 8);
  held.hold(7, guid(3));
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::vector<int> released;
  held.release_matched([](const dds_guid_t&) { return false; },
                       [&](int v) { released.push_back(v); });
  EXPECT_EQ(released, std::vector<int>{7});
}

TEST(HeldUntilMatched, IsFullAtItsCapacity) {
  HeldUntilMatched<int> held(std::chrono::hours(1), 2);
  EXPECT_FALSE(held.full());
  held.hold(1, guid(1));
  held.hold(2, guid(1));
  EXPECT_TRUE(held.full());
}

}  // namespace matching_test
}  // namespace comap::dds
