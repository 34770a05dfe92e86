#pragma once
// The QoS profiles of DESIGN.md, one function per topic family.
#include <dds/dds.h>

#include <memory>

namespace comap::dds {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

// comap/scan: reliable, transient-local with a durability-service history, so a
// (re)started master receives every scan its slaves still hold; the slave unregisters a
// scan's instance once the master acknowledged it, which frees it from the writer's history.
// History keep-all; the durability-service history is keep-last 1 per instance (each scan
// is its own instance), so an unregistered (acknowledged) scan really leaves the
// transient-local history, which keep-all there does not do in Cyclone 0.10. A write may
// block up to `max_blocking` while a 150 KB scan drains; it never silently drops.
Qos scan_qos();
// comap/scan_ack and comap/map_request / comap/map_reply: reliable, keep-all, volatile.
Qos reliable_qos();
// comap/status: best-effort heartbeat, keep-last 1, automatic liveliness with a lease.
Qos status_qos(double lease_seconds = 3.0);
// comap/landmarks and comap/task: reliable, transient-local, keep-last 1 per key.
Qos latched_qos();

}  // namespace comap::dds
