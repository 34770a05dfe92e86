#include "scan_outbox.h"

#include <gtest/gtest.h>

namespace comap::slave {
namespace scan_outbox_test {

using std::chrono::seconds;
using Seqs = std::vector<std::uint32_t>;
const auto t0 = ScanOutbox::Clock::time_point{} + seconds(100);

TEST(ScanOutbox, EachScanCompletesExactlyOnce) {
  ScanOutbox outbox;
  for (std::uint32_t seq = 0; seq < 5; ++seq) outbox.queued(seq);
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
  EXPECT_EQ(outbox.acknowledged(), 3u);
  EXPECT_EQ(outbox.repeated_acks(), 1u);
}

// What the robot waited: from the first send to the acknowledgement, resends included; a scan
// never sent in this run (acknowledged from an earlier run's send) gives no sample.
TEST(ScanOutbox, TheAcknowledgementLatencyRunsFromTheFirstSend) {
  ScanOutbox outbox(ResendOptions{seconds(1), seconds(4)});
  outbox.queued(1);
  outbox.queued(2);
  outbox.queued(3, true);
  outbox.sent(1, t0);
  outbox.sent(2, t0);
  outbox.sent(2, t0 + seconds(1));  // a resend
  outbox.acknowledge(1, scan::AckStatus::stored, t0 + std::chrono::milliseconds(250));
  outbox.acknowledge(2, scan::AckStatus::duplicate, t0 + std::chrono::milliseconds(1500));
  outbox.acknowledge(3, scan::AckStatus::stored, t0 + seconds(9));
  EXPECT_EQ(outbox.ack_latency().samples(), (std::vector<double>{0.25, 1.5}));
}

TEST(ScanOutbox, QueueingAnAcknowledgedScanAgainDoesNotMakeItPendingAgain) {
  ScanOutbox outbox;
  outbox.queued(1);
  outbox.sent(1, t0);
  outbox.acknowledge(1, scan::AckStatus::stored);
  outbox.queued(1);
  EXPECT_EQ(outbox.pending(), 0u);
  EXPECT_TRUE(outbox.knows(1));
  EXPECT_FALSE(outbox.holds(1));
  EXPECT_EQ(outbox.published_count(), 1u);
}

TEST(ScanOutbox, AQueuedScanIsDueUntilItIsSentAndRestoredOnesComeFirst) {
  ScanOutbox outbox;
  outbox.queued(7, true);  // left pending by an earlier run
  outbox.queued(8, true);
  outbox.queued(0);  // the source starts again at 0
  outbox.queued(7);  // already pending: keeps its place
  EXPECT_EQ(outbox.due(t0), (Seqs{7, 8, 0}));
  EXPECT_EQ(outbox.restored(), 2u);
  // A send that timed out is not recorded: the scan stays due.
  outbox.sent(7, t0);
  EXPECT_EQ(outbox.due(t0 + seconds(1)), (Seqs{8, 0}));
  EXPECT_EQ(outbox.published_count(), 1u);
  EXPECT_EQ(outbox.resends(), 0u);
}

TEST(ScanOutbox, AScanUnacknowledgedForItsIntervalIsDueAgainWithTheIntervalDoubled) {
  ScanOutbox outbox({seconds(5), seconds(12)});
  outbox.queued(1);
  outbox.queued(2);
  outbox.sent(1, t0);
  outbox.sent(2, t0 + seconds(2));
  EXPECT_TRUE(outbox.due(t0 + seconds(4)).empty());
  EXPECT_EQ(outbox.due(t0 + seconds(5)), Seqs{1});
  outbox.sent(1, t0 + seconds(5));
  EXPECT_EQ(outbox.due(t0 + seconds(7)), Seqs{2});
  outbox.sent(2, t0 + seconds(7));
  // Scan 1 now waits 10 s, then 12 s (the cap) rather than 20 s.
  EXPECT_TRUE(outbox.due(t0 + seconds(14)).empty());
  EXPECT_EQ(outbox.due(t0 + seconds(15)), Seqs{1});
  outbox.sent(1, t0 + seconds(15));
  EXPECT_EQ(outbox.due(t0 + seconds(26)), Seqs{2});  // since 17 s
  EXPECT_EQ(outbox.due(t0 + seconds(27)), (Seqs{1, 2}));
  EXPECT_EQ(outbox.resends(), 3u);
  EXPECT_EQ(outbox.published_count(), 2u);
}

TEST(ScanOutbox, AnAcknowledgedScanIsNeverDue) {
  ScanOutbox outbox;
  outbox.queued(1);
  outbox.sent(1, t0);
  outbox.acknowledge(1, scan::AckStatus::duplicate);
  EXPECT_TRUE(outbox.due(t0 + seconds(3600)).empty());
  outbox.sent(1, t0 + seconds(3600));  // a late resend of a completed scan changes nothing
  EXPECT_EQ(outbox.resends(), 0u);
}

}  // namespace scan_outbox_test
}  // namespace comap::slave
