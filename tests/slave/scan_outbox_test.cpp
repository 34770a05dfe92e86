#include "scan_outbox.h"

#include <gtest/gtest.h>

namespace comap::slave {
namespace scan_outbox_test {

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

using std::chrono::seconds;

TEST(ScanOutbox, AScanUnacknowledgedForItsIntervalIsDueAgainWithTheIntervalDoubled) {
  ScanOutbox outbox({seconds(5), seconds(12)});
  const auto t0 = ScanOutbox::Clock::time_point{} + seconds(100);
  outbox.published(1, t0);
  outbox.published(2, t0 + seconds(2));
  EXPECT_TRUE(outbox.due_for_resend(t0 + seconds(4)).empty());
  EXPECT_EQ(outbox.due_for_resend(t0 + seconds(5)), std::vector<std::uint32_t>{1});
  outbox.resent(1, t0 + seconds(5));
  EXPECT_EQ(outbox.due_for_resend(t0 + seconds(7)), std::vector<std::uint32_t>{2});
  outbox.resent(2, t0 + seconds(7));
  // Scan 1 now waits 10 s, then 12 s (the cap) rather than 20 s.
  EXPECT_TRUE(outbox.due_for_resend(t0 + seconds(14)).empty());
  EXPECT_EQ(outbox.due_for_resend(t0 + seconds(15)), std::vector<std::uint32_t>{1});
  outbox.resent(1, t0 + seconds(15));
  EXPECT_EQ(outbox.due_for_resend(t0 + seconds(26)), std::vector<std::uint32_t>{2});  // since 17 s
  EXPECT_EQ(outbox.due_for_resend(t0 + seconds(27)), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(outbox.resends(), 3u);
}

TEST(ScanOutbox, AnAcknowledgedScanIsNeverDue) {
  ScanOutbox outbox;
  const auto t0 = ScanOutbox::Clock::time_point{};
  outbox.published(1, t0);
  outbox.acknowledge(1, scan::AckStatus::duplicate);
  EXPECT_TRUE(outbox.due_for_resend(t0 + seconds(3600)).empty());
  outbox.resent(1, t0 + seconds(3600));  // a late resend of a completed scan changes nothing
  EXPECT_EQ(outbox.resends(), 0u);
}

}  // namespace scan_outbox_test
}  // namespace comap::slave
