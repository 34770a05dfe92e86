#pragma once
// One DDS partition per robot: how a robot id is bound to the participant that speaks for it
// (docs/architecture.md, "Deployments: a secure domain").
//
// DDS Security grants rights per topic and partition, never per field of a sample, so a grant
// cannot say "this certificate may publish scans whose robot_id is rosi-1". A partition can:
// a slave publishes comap/scan and comap/status only in partition "robot.<its id>", and the
// secure domain's permissions let each robot's certificate publish only in its own
// partition (deployments/secure/make-identities.sh). The master reads the default partition
// and "robot.*"; for each sample it looks up the partition its writer offered (the writer's
// discovery data) and drops a sample whose robot_id is not the partition's. Without security
// the partition routes the same way; the binding then holds only against mistakes, not
// against a hostile participant, and writers in the default partition (third-party robots,
// tools) still speak for any id, as before. Under the secure governance nobody may publish
// scans or status in the default partition.
#include <dds/dds.h>

#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dds/qos.h"

namespace comap::dds {

inline constexpr std::string_view kRobotPartitionPrefix = "robot.";

// "robot.<robot_id>".
std::string robot_partition(std::string_view robot_id);
// `qos` published (or read) in exactly `partition`.
Qos in_partition(Qos qos, const std::string& partition);
// `qos` read in the default partition and every robot's partition ("robot.*").
Qos in_default_and_robot_partitions(Qos qos);

// Whom a writer may speak for, from the partitions it offered.
struct WriterScope {
  enum class Kind {
    any_robot,  // the default partition only: unbound (no partition, or "")
    one_robot,  // exactly one "robot.<id>": only that id
    none,       // anything else (several partitions, a wildcard): nobody
  };
  Kind kind = Kind::none;
  std::string robot_id;  // one_robot only

  bool may_speak_for(std::string_view id) const {
    return kind == Kind::any_robot || (kind == Kind::one_robot && id == robot_id);
  }
};
WriterScope scope_of_partitions(const std::vector<std::string>& partitions);

// The scope of each remote writer that `reader` matches, by publication handle (a sample's
// dds_sample_info_t::publication_handle). Recorded when the writer is matched (a listener on
// the reader), so the samples of a writer that has left since are still judged by its
// partition; a writer never seen matched has scope none. At most kMaxWriters kept (beyond:
// the oldest forgotten). The listener is the reader's own: one WriterScopes per reader, which
// must outlive nothing of the reader's (destroy it first).
class WriterScopes {
 public:
  static constexpr std::size_t kMaxWriters = 1024;
  explicit WriterScopes(dds_entity_t reader);
  ~WriterScopes();
  WriterScopes(const WriterScopes&) = delete;
  WriterScopes& operator=(const WriterScopes&) = delete;

  WriterScope of(dds_instance_handle_t publication);

 private:
  static void on_matched(dds_entity_t reader, dds_subscription_matched_status_t status, void* self);
  // Records `publication` if it is matched now; false if it is not.
  bool record(dds_instance_handle_t publication);
  void record_all_matched();

  dds_entity_t reader_;
  std::mutex mutex_;
  std::map<dds_instance_handle_t, WriterScope> scopes_;
  std::deque<dds_instance_handle_t> order_;  // oldest first
};

}  // namespace comap::dds
