#include "dds/endpoints.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "common/dds/test_scans.h"
#include "dds/scan_convert.h"
#include "dds/waitset.h"

namespace comap::dds {
namespace endpoints_test {

std::string loopback_profile() { return COMAP_SOURCE_ROOT "/deployments/cyclone/loopback.xml"; }

// A domain id of this test process's own, so parallel test runs never meet.
dds_domainid_t private_domain(int offset) {
  return static_cast<dds_domainid_t>(100 + (getpid() * 7 + offset) % 120);
}

TEST(DdsAdapter, MissingProfileIsAnErrorNamingTheFile) {
  try {
    Participant p({0, "/nonexistent/profile.xml"});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profile.xml"), std::string::npos);
  }
}

TEST(DdsAdapter, MalformedProfileIsADdsError) {
  const std::string path = ::testing::TempDir() + "/bad_profile.xml";
  std::ofstream(path)
      << "<CycloneDDS><Domain><NoSuchElement>1</NoSuchElement></Domain></CycloneDDS>";
  EXPECT_THROW(Participant({private_domain(1), path}), DdsError);
}

TEST(DdsAdapter, InvalidDomainIdIsADdsErrorSayingWhatFailed) {
  try {
    Participant p({DDS_DOMAIN_DEFAULT - 1, ""});
    FAIL() << "no error";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("creating DDS"), std::string::npos);
    EXPECT_LT(e.code(), 0);
  }
}

TEST(DdsAdapter, CheckTurnsReturnCodesIntoTypedErrors) {
  EXPECT_EQ(check(5, "ok"), 5);
  try {
    check(DDS_RETCODE_TIMEOUT, "waiting for godot");
    FAIL();
  } catch (const DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_TIMEOUT);
    EXPECT_NE(std::string(e.what()).find("waiting for godot"), std::string::npos);
  }
}

TEST(DdsAdapter, WritingOnADeletedWriterThrows) {
  Participant p({private_domain(2), loopback_profile()});
  Writer<comap_msg_ScanAck> writer(p, reliable_qos());
  dds_delete(writer.get());
  comap_msg_ScanAck ack{};
  EXPECT_THROW(writer.write(ack), DdsError);
}

TEST(DdsAdapter, LargeScanCrossesReliablyWithScanQos) {
  Participant p({private_domain(3), loopback_profile()});
  Writer<comap_msg_Scan> writer(p, scan_qos());
  Reader<comap_msg_Scan> reader(p, scan_qos());
  WaitSet waitset(p);
  waitset.attach_data(reader.get());
  // 120 x 400 = one full RoSi image, about 150 KB on the wire.
  constexpr int kScans = 20;
  for (std::uint32_t seq = 0; seq < kScans; ++seq) {
    const WireScan wire(testing_support::make_test_scan(seq, 120, 400, seq));
    writer.write(wire.msg());
  }
  int received = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (received < kScans && std::chrono::steady_clock::now() < deadline) {
    waitset.wait(1.0);
    received += reader.take_each([&](const comap_msg_Scan& msg, const dds_sample_info_t&) {
      EXPECT_EQ(msg.image.ranges_mm._length, 48000u);
    });
  }
  EXPECT_EQ(received, kScans);
}

TEST(DdsAdapter, GuardConditionWakesAWaitingThread) {
  Participant p({private_domain(4), loopback_profile()});
  WaitSet waitset(p);
  std::thread waker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    waitset.wake();
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_GE(waitset.wait(10.0), 1);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  waker.join();
}

// Cyclone reuses a reader's cached loan for a smaller take and fills one pointer per sample of
// that loan: measured here on a raw dds_take into an array with a guard past max_samples, and
// the wrapper must give every take at least that many slots (a 64-sample take after a
// 256-sample one overran its array and corrupted the heap).
TEST(DdsAdapter, ASmallTakeAfterALargeOneGetsAPointerArrayAsLongAsTheLoan) {
  Participant p({private_domain(6), loopback_profile()});
  Writer<comap_msg_ScanAck> writer(p, reliable_qos());
  Reader<comap_msg_ScanAck> reader(p, reliable_qos());
  WaitSet waitset(p);
  waitset.attach_data(reader.get());
  const auto send = [&](std::uint32_t first, std::uint32_t n) {
    for (std::uint32_t seq = first; seq < first + n; ++seq) {
      comap_msg_ScanAck ack{};
      std::snprintf(ack.robot_id, sizeof ack.robot_id, "rosi-1");
      ack.seq = seq;
      writer.write(ack);
    }
  };
  const auto take_all = [&](std::uint32_t n, std::size_t max_samples) {
    std::uint32_t got = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (got < n && std::chrono::steady_clock::now() < deadline) {
      waitset.wait(0.2);
      got += static_cast<std::uint32_t>(
          reader.take_each([](const comap_msg_ScanAck&, const dds_sample_info_t&) {}, max_samples));
    }
    return got;
  };
  // A take of 256 leaves Cyclone a loan of 256 samples; then smaller takes on the wrapper.
  send(0, 300);
  EXPECT_EQ(take_all(300, 256), 300u);
  send(300, 100);
  EXPECT_EQ(take_all(100, 4), 100u);
  EXPECT_GE(reader.pointer_slots(4), 256u);

  // The raw call: how many pointers Cyclone sets for a take of 4 into an array whose slots
  // beyond the wrapper's hold a marker (those must stay untouched).
  send(400, 8);
  ASSERT_GE(waitset.wait(5.0), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  void* const marker = &waitset;
  const std::size_t slots = reader.pointer_slots(4);
  std::vector<void*> buffers(slots + 64, marker);
  buffers[0] = nullptr;
  std::vector<dds_sample_info_t> infos(4);
  const dds_return_t n = dds_take(reader.get(), buffers.data(), infos.data(), 4, 4);
  ASSERT_GT(n, 0);
  std::size_t written = 0;
  for (std::size_t i = 0; i < buffers.size(); ++i)
    if (buffers[i] != marker) written = i + 1;
  ASSERT_EQ(dds_return_loan(reader.get(), buffers.data(), n), DDS_RETCODE_OK);
  std::printf("[ measured ] a take of 4 after one of 256 set %zu pointers\n", written);
  EXPECT_LE(written, slots);
}

}  // namespace endpoints_test
}  // namespace comap::dds

namespace comap::dds {
namespace endpoints_test {

// The slave releases acknowledged scans by unregistering their instances; a master that
// joins later must then receive only the scans still owed an acknowledgement.
TEST(DdsAdapter, LateJoiningReaderGetsOnlyScansStillRegistered) {
  Participant p({private_domain(5), loopback_profile()});
  Writer<comap_msg_Scan> writer(p, scan_qos());
  for (std::uint32_t seq = 0; seq < 4; ++seq) {
    const WireScan wire(testing_support::make_test_scan(seq));
    writer.write(wire.msg());
  }
  for (std::uint32_t seq : {0u, 2u}) {
    comap_msg_Scan key{};
    std::snprintf(key.robot_id, sizeof key.robot_id, "rosi-1");
    key.seq = seq;
    writer.unregister(key);
  }
  Reader<comap_msg_Scan> late(p, scan_qos());
  WaitSet waitset(p);
  waitset.attach_data(late.get());
  std::vector<std::uint32_t> seqs;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < deadline) {
    waitset.wait(0.2);
    late.take_each(
        [&](const comap_msg_Scan& msg, const dds_sample_info_t&) { seqs.push_back(msg.seq); });
  }
  EXPECT_EQ(seqs, (std::vector<std::uint32_t>{1, 3}));
}

}  // namespace endpoints_test
}  // namespace comap::dds
