#include "scan/ack_status.h"

#include <gtest/gtest.h>

namespace comap::scan {
namespace ack_status_test {

TEST(AckStatus, NamesAreTheCounterAndReportKeys) {
  EXPECT_EQ(ack_status_name(AckStatus::stored), "stored");
  EXPECT_EQ(ack_status_name(AckStatus::duplicate), "duplicate");
  EXPECT_EQ(ack_status_name(AckStatus::rejected), "rejected");
}

}  // namespace ack_status_test
}  // namespace comap::scan
