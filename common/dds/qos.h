#pragma once
// The QoS of every topic (docs/architecture.md, "Topics and QoS"), one function per use.
//
// What a participant may do to the master is part of the choice: a writer the master owns
// never waits for a reader that does not acknowledge (keep-last history: Cyclone throttles
// only keep-all writers), and a reader the master owns holds a bounded number of samples, so a
// flood is refused by back-pressure instead of growing the master's memory.
#include <dds/dds.h>

#include <memory>

namespace comap::dds {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

// comap/scan, the slave's writer: reliable, transient-local with a durability-service history,
// so a (re)started master receives every scan its slaves still hold; the slave unregisters a
// scan's instance once the master acknowledged it, which frees it from the writer's history.
// History keep-all; the durability-service history is keep-last 1 per instance (each scan
// is its own instance), so an unregistered (acknowledged) scan really leaves the
// transient-local history, which keep-all there does not do in Cyclone 0.10. A write may
// block up to 10 s while a large scan drains; it never silently drops. Destination order by
// source timestamp.
Qos scan_qos();
// comap/scan, the master's reader: scan_qos() with at most kScanReaderSamples samples held
// (about 85 MB of RoSi scans); beyond that reliable writers wait and retransmit.
inline constexpr int kScanReaderSamples = 256;
Qos scan_reader_qos();
// comap/scan_ack, the master's writer: reliable, volatile, keep-last kAcksPerRobot per robot
// (ScanAck is keyed by robot): never blocks on a reader that does not acknowledge. A slave
// has at most its window of scans in flight, far fewer than the depth.
inline constexpr int kAcksPerRobot = 256;
Qos ack_qos();
// comap/map_reply, the master's writer: reliable, volatile, keep-last kRepliesPerClient per
// client (MapReply is keyed by client): a client that does not read loses only its own
// oldest replies. The depth covers the chunks of one large export.
inline constexpr int kRepliesPerClient = 64;
Qos reply_qos();
// comap/map_request, the master's reader: reliable, volatile, keep-last kRequestsPerClient per
// client: a client that floods requests overwrites its own oldest ones.
inline constexpr int kRequestsPerClient = 16;
Qos request_reader_qos();
// Readers of comap/scan_ack and comap/map_reply, and the query's request writer: reliable,
// keep-all, volatile.
Qos reliable_qos();
// comap/status: best-effort heartbeat, keep-last 1, automatic liveliness with a lease.
Qos status_qos(double lease_seconds = 3.0);
// comap/landmarks and comap/task: reliable, transient-local, keep-last 1 per key: a late
// joiner gets the latest value of every key, and the writer never blocks.
Qos latched_qos();
// comap/stereo: reliable, keep-all, volatile for the camera's writer; the master's reader keeps
// the last kStereoReaderFrames frames (about 7 MB at 640 x 480): when the camera is faster
// than the landmark extractor, the oldest frames are dropped (the reader counts them by the
// frames' seq), and Cyclone's receive thread, shared with the scans, never waits for it.
inline constexpr int kStereoReaderFrames = 4;
Qos stereo_qos();
Qos stereo_reader_qos();

}  // namespace comap::dds
