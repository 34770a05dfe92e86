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
