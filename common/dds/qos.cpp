#include "dds/qos.h"

namespace comap::dds {

namespace {

Qos make() { return Qos(dds_create_qos()); }

Qos reliable(dds_durability_kind_t durability, dds_duration_t max_blocking) {
  Qos q = make();
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, max_blocking);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  dds_qset_durability(q.get(), durability);
  return q;
}

}  // namespace

Qos scan_qos() {
  Qos q = reliable(DDS_DURABILITY_TRANSIENT_LOCAL, DDS_SECS(10));
  // Keep-all for reliable delivery; the durability service keeps the last sample of each
  // instance (each scan is its own instance), so an unregistered, i.e. acknowledged, scan
  // leaves the transient-local history. Keep-last history would do that too but costs
  // ten times the throughput in Cyclone 0.10.
  dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  // Each scan is its own instance (key robot_id + seq); no bound on how many wait.
  dds_qset_resource_limits(q.get(), DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                           DDS_LENGTH_UNLIMITED);
  dds_qset_destination_order(q.get(), DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP);
  return q;
}

Qos scan_reader_qos() {
  Qos q = scan_qos();
  dds_qset_resource_limits(q.get(), kScanReaderSamples, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

Qos ack_qos() {
  Qos q = reliable(DDS_DURABILITY_VOLATILE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kAcksPerRobot);
  return q;
}

Qos reply_qos() {
  Qos q = reliable(DDS_DURABILITY_VOLATILE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kRepliesPerClient);
  return q;
}

Qos request_reader_qos() {
  Qos q = reliable(DDS_DURABILITY_VOLATILE, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kRequestsPerClient);
  return q;
}

Qos reliable_qos() { return reliable(DDS_DURABILITY_VOLATILE, DDS_SECS(10)); }

Qos status_qos(double lease_seconds) {
  Qos q = make();
  dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC,
                      static_cast<dds_duration_t>(lease_seconds * 1e9));
  return q;
}

Qos latched_qos() {
  Qos q = reliable(DDS_DURABILITY_TRANSIENT_LOCAL, DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  return q;
}

Qos stereo_qos() { return reliable(DDS_DURABILITY_VOLATILE, DDS_SECS(10)); }

Qos stereo_reader_qos() {
  Qos q = stereo_qos();
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, kStereoReaderFrames);
  return q;
}

}  // namespace comap::dds
