#include "scan_outbox.h"

#include <gtest/gtest.h>

namespace comap::slave {
namespace {

TEST(ScanOutbox, EachScanCompletesExactlyOnce) {
  ScanOutbox outbox;
  for (std::uint32_t seq = 0; seq < 5; ++seq) outbox.published(seq);
  EXPECT_EQ(outbox.pending(), 5u);
  EXPECT_EQ(outbox.acknowledge(2, scan::AckStatus::stored), AckEffect::completed);
  EXPECT_EQ(outbox.acknowledge(2, scan::AckStatus::duplicate), AckEffect::repeated);
  EXPECT_EQ(outbox.acknowledge(9, scan::AckStatus::stored), AckEffect::unknown);
  EXPECT_EQ(outbox.acknowledge(3, scan::AckStatus::rejected), AckEffect::completed);
  EXPECT_EQ(outbox.acknowledge(4, scan::AckStatus::duplicate), AckEffect::completed);
  EXPECT_EQ(outbox.pending(), 2u);
  EXPECT_EQ(outbox.stored(), 1u);
  EXPECT_EQ(outbox.rejected(), 1u);
  EXPECT_EQ(outbox.duplicates(), 1u);
  EXPECT_EQ(outbox.repeated_acks(), 1u);
}

TEST(ScanOutbox, RepublishingAnAcknowledgedScanDoesNotMakeItPendingAgain) {
  ScanOutbox outbox;
  outbox.published(1);
  outbox.acknowledge(1, scan::AckStatus::stored);
  outbox.published(1);
  EXPECT_EQ(outbox.pending(), 0u);
  EXPECT_EQ(outbox.published_count(), 1u);
}

}  // namespace
}  // namespace comap::slave
