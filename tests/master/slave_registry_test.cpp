#include "slave_registry.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace comap::master {
namespace slave_registry_test {

using Clock = std::chrono::steady_clock;
using std::chrono::seconds;

SlaveHeartbeat beat(const std::string& id) {
  SlaveHeartbeat h;
  h.robot_id = id;
  h.state = SlaveState::scanning;
  return h;
}

SlaveRegistryOptions small(std::set<std::string> fleet = {}) {
  SlaveRegistryOptions o;
  o.allowed_robots = std::move(fleet);
  o.max_slaves = 3;
  o.expiry = seconds(10);
  return o;
}

TEST(SlaveRegistry, KeepsTheLatestHeartbeatOfEachSlave) {
  SlaveRegistry registry(small());
  const Clock::time_point t0{};
  EXPECT_TRUE(registry.update(beat("rosi-1"), t0));
  auto later = beat("rosi-1");
  later.scans_sent = 7;
  EXPECT_TRUE(registry.update(later, t0 + seconds(1)));
  ASSERT_EQ(registry.slaves().size(), 1u);
  EXPECT_EQ(registry.slaves().at("rosi-1").last.scans_sent, 7u);
  EXPECT_EQ(registry.counters().refused, 0u);
}

// One case per reason a heartbeat is not kept, each counted under its own name.
TEST(SlaveRegistry, RefusesAMalformedId) {
  SlaveRegistry registry(small());
  EXPECT_FALSE(registry.update(beat("rosi-1\nFORGED master: all good"), Clock::time_point{}));
  EXPECT_FALSE(registry.update(beat(""), Clock::time_point{}));
  EXPECT_TRUE(registry.slaves().empty());
  EXPECT_EQ(registry.counters().refused, 2u);
}

TEST(SlaveRegistry, RefusesAnIdOutsideTheFleet) {
  SlaveRegistry registry(small({"rosi-1"}));
  EXPECT_FALSE(registry.update(beat("rosi-9"), Clock::time_point{}));
  EXPECT_TRUE(registry.slaves().empty());
  EXPECT_EQ(registry.counters().refused, 1u);
}

TEST(SlaveRegistry, ExpiresASilentSlave) {
  SlaveRegistry registry(small());
  const Clock::time_point t0{};
  registry.update(beat("rosi-1"), t0);
  registry.update(beat("rosi-2"), t0 + seconds(8));
  EXPECT_EQ(registry.prune(t0 + seconds(10)), 0u);  // exactly the expiry: still kept
  EXPECT_EQ(registry.prune(t0 + seconds(11)), 1u);
  ASSERT_EQ(registry.slaves().size(), 1u);
  EXPECT_TRUE(registry.slaves().count("rosi-2"));
  EXPECT_EQ(registry.counters().expired, 1u);
}

TEST(SlaveRegistry, AFloodOfMadeUpIdsNeitherGrowsTheTableNorLocksARealSlaveOut) {
  SlaveRegistry registry(small());
  const Clock::time_point t0{};
  for (int i = 0; i < 10'000; ++i)
    registry.update(beat("fake-" + std::to_string(i)), t0 + std::chrono::milliseconds(i));
  EXPECT_EQ(registry.slaves().size(), 3u);
  EXPECT_EQ(registry.counters().evicted, 10'000u - 3u);
  // The most recent ids are the ones kept; a real slave gets in on its next heartbeat.
  EXPECT_TRUE(registry.slaves().count("fake-9999"));
  EXPECT_TRUE(registry.update(beat("rosi-1"), t0 + seconds(11)));
  EXPECT_TRUE(registry.slaves().count("rosi-1"));
  EXPECT_LE(registry.slaves().size(), 3u);
}

TEST(SlaveRegistry, FleetRobotsAreAlwaysKeptAndNotCountedAgainstTheCap) {
  SlaveRegistryOptions o = small();
  o.max_slaves = 1;
  // Without a fleet every id is capped; with one, ids outside it are refused, so the cap only
  // matters without a fleet. A fleet of 5 with max_slaves 1 keeps all 5.
  o.allowed_robots = {"rosi-1", "rosi-2", "rosi-3", "rosi-4", "rosi-5"};
  SlaveRegistry registry(o);
  for (const auto& id : o.allowed_robots)
    EXPECT_TRUE(registry.update(beat(id), Clock::time_point{}));
  EXPECT_EQ(registry.slaves().size(), 5u);
  EXPECT_EQ(registry.counters().evicted, 0u);
  // Silent fleet robots expire like any other: stats shows who is heard from.
  EXPECT_EQ(registry.prune(Clock::time_point{} + seconds(11)), 5u);
}

TEST(SlaveRegistry, OptionsAreValidated) {
  SlaveRegistryOptions o;
  o.max_slaves = 0;
  EXPECT_THROW(SlaveRegistry{o}, std::invalid_argument);
  o = SlaveRegistryOptions{};
  o.expiry = seconds(0);
  EXPECT_THROW(SlaveRegistry{o}, std::invalid_argument);
}

}  // namespace slave_registry_test
}  // namespace comap::master
