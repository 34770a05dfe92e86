#include "dds/shutdown.h"

#include <gtest/gtest.h>

namespace comap::dds {
namespace shutdown_test {

TEST(ShutdownSignal, CallbacksRunOnceAndAForgottenOneNever) {
  ShutdownSignal shutdown;
  int kept = 0, forgotten = 0;
  const auto keep = shutdown.on_request([&] { ++kept; });
  {
    const auto gone = shutdown.on_request([&] { ++forgotten; });
  }
  const auto throws = shutdown.on_request([] { throw std::runtime_error("waitset gone"); });
  EXPECT_FALSE(shutdown.requested());
  shutdown.request();
  shutdown.request();
  EXPECT_TRUE(shutdown.requested());
  EXPECT_EQ(kept, 1);
  EXPECT_EQ(forgotten, 0);
  int late = 0;
  const auto after = shutdown.on_request([&] { ++late; });  // already requested: runs at once
  EXPECT_EQ(late, 1);
}

}  // namespace shutdown_test
}  // namespace comap::dds
