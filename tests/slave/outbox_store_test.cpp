#include "outbox_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "support/scratch_dir.h"

namespace comap::slave {
namespace outbox_store_test {

namespace fs = std::filesystem;
using Seqs = std::vector<std::uint32_t>;

class OutboxStoreTest : public testing::Test {
 protected:
  std::string path(const std::string& name = "outbox.db") const {
    return (scratch_.path() / name).string();
  }
  // Removed after the test unless it failed (kept for the post-mortem).
  testing_support::ScratchDir scratch_{"outbox-store"};
};

OutboxScan make_scan(std::uint32_t seq, std::size_t bytes = 100) {
  OutboxScan scan;
  scan.seq = seq;
  scan.stamp_ns = 1'700'000'000'000'000'000 + seq;
  scan.payload.resize(bytes);
  for (std::size_t i = 0; i < bytes; ++i) scan.payload[i] = static_cast<std::uint8_t>(i * 7 + seq);
  if (bytes > 0) scan.payload[0] = 0;  // embedded zeros survive
  return scan;
}

// An OutboxError whose message contains every one of `parts`.
template <typename F>
::testing::AssertionResult fails_naming(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
  } catch (const OutboxError& e) {
    for (const auto& p : parts)
      if (std::string(e.what()).find(p) == std::string::npos)
        return ::testing::AssertionFailure() << "'" << e.what() << "' does not name '" << p << "'";
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "no OutboxError";
}

TEST_F(OutboxStoreTest, PendingScansSurviveReopeningInTheOrderTheyWerePut) {
  {
    OutboxStore outbox(path(), "rosi-1");
    for (const std::uint32_t seq : {5u, 3u, 9u, 4u}) EXPECT_TRUE(outbox.put(make_scan(seq)));
    outbox.remove({3, 42});  // 42 was never pending: ignored
    EXPECT_EQ(outbox.size(), 3u);
  }
  OutboxStore outbox(path(), "rosi-1");
  EXPECT_EQ(outbox.pending(), (Seqs{5, 9, 4}));
  const auto scan = outbox.get(9);
  ASSERT_TRUE(scan.has_value());
  EXPECT_EQ(scan->payload, make_scan(9).payload);
  EXPECT_EQ(scan->stamp_ns, make_scan(9).stamp_ns);
  EXPECT_FALSE(outbox.get(3).has_value());
  outbox.remove({5, 9, 4});
  EXPECT_EQ(outbox.size(), 0u);
  EXPECT_TRUE(outbox.pending().empty());
}

TEST_F(OutboxStoreTest, PuttingAPendingSeqAgainKeepsTheFirstCopy) {
  OutboxStore outbox(path(), "rosi-1");
  EXPECT_TRUE(outbox.put(make_scan(1, 10)));
  EXPECT_FALSE(outbox.put(make_scan(1, 20)));
  EXPECT_EQ(outbox.get(1)->payload.size(), 10u);
  // Once removed (acknowledged), the seq may be put again: the master answers for it.
  outbox.remove({1});
  EXPECT_TRUE(outbox.put(make_scan(1, 20)));
}

// What a slave killed at any moment leaves behind: every put that returned is there.
TEST_F(OutboxStoreTest, AProcessKilledWithoutClosingLeavesEveryPutScan) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto* outbox = new OutboxStore(path(), "rosi-1");  // never closed
    for (std::uint32_t seq = 0; seq < 6; ++seq) outbox->put(make_scan(seq, 150'000));
    outbox->remove({2});
    _exit(0);  // as abrupt as kill -9 for the file: no destructor, no close
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  OutboxStore outbox(path(), "rosi-1");
  EXPECT_EQ(outbox.pending(), (Seqs{0, 1, 3, 4, 5}));
  EXPECT_EQ(outbox.get(5)->payload, make_scan(5, 150'000).payload);
}

TEST_F(OutboxStoreTest, AnotherRobotsOutboxIsRefusedNamingBoth) {
  { OutboxStore outbox(path(), "rosi-1"); }
  EXPECT_TRUE(fails_naming([&] { OutboxStore(path(), "rosi-2"); }, {path(), "rosi-1", "rosi-2"}));
}

TEST_F(OutboxStoreTest, ASecondSlaveOnTheSameOutboxIsRefusedWhileTheFirstHasIt) {
  OutboxStore first(path(), "rosi-1");
  first.put(make_scan(1));
  EXPECT_TRUE(fails_naming([&] { OutboxStore(path(), "rosi-1"); }, {path(), "another slave"}));
  EXPECT_EQ(first.size(), 1u);  // the first is unaffected
}

TEST_F(OutboxStoreTest, AFileThatIsNotAnOutboxIsRefusedNamingIt) {
  std::ofstream(path("text.db")) << "not a database, just text that is long enough to be read\n";
  EXPECT_TRUE(fails_naming([&] { OutboxStore(path("text.db"), "rosi-1"); }, {path("text.db")}));
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path("other.db").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t(x)", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  EXPECT_TRUE(fails_naming([&] { OutboxStore(path("other.db"), "rosi-1"); },
                           {path("other.db"), "not a comap outbox"}));
  EXPECT_TRUE(fails_naming([&] { OutboxStore(path("missing-dir/outbox.db"), "rosi-1"); },
                           {path("missing-dir/outbox.db")}));
}

}  // namespace outbox_store_test
}  // namespace comap::slave
