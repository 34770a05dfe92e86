#include "dds/robot_partition.h"

#include <algorithm>

#include "dds/error.h"

namespace comap::dds {

namespace {

bool has_wildcard(std::string_view s) {
  return s.find_first_of("*?[]\\") != std::string_view::npos;
}

}  // namespace

std::string robot_partition(std::string_view robot_id) {
  return std::string(kRobotPartitionPrefix) + std::string(robot_id);
}

Qos in_partition(Qos qos, const std::string& partition) {
  dds_qset_partition1(qos.get(), partition.c_str());
  return qos;
}

Qos in_default_and_robot_partitions(Qos qos) {
  const std::string robots = robot_partition("*");
  const char* names[] = {"", robots.c_str()};
  dds_qset_partition(qos.get(), 2, names);
  return qos;
}

WriterScope scope_of_partitions(const std::vector<std::string>& partitions) {
  WriterScope scope;
  if (partitions.empty() ||
      std::all_of(partitions.begin(), partitions.end(), [](const auto& p) { return p.empty(); })) {
    scope.kind = WriterScope::Kind::any_robot;
    return scope;
  }
  if (partitions.size() != 1) return scope;
  const std::string_view p = partitions.front();
  if (p.substr(0, kRobotPartitionPrefix.size()) != kRobotPartitionPrefix || has_wildcard(p))
    return scope;
  scope.robot_id = std::string(p.substr(kRobotPartitionPrefix.size()));
  if (scope.robot_id.empty()) return scope;
  scope.kind = WriterScope::Kind::one_robot;
  return scope;
}

WriterScopes::WriterScopes(dds_entity_t reader) : reader_(reader) {
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_subscription_matched(listener, &WriterScopes::on_matched);
  const dds_return_t rc = dds_set_listener(reader_, listener);
  dds_delete_listener(listener);
  check(rc, "setting the writer-scope listener");
  record_all_matched();  // those matched before the listener was set
}

WriterScopes::~WriterScopes() { dds_set_listener(reader_, nullptr); }

void WriterScopes::on_matched(dds_entity_t, dds_subscription_matched_status_t status, void* self) {
  if (status.current_count_change > 0)
    static_cast<WriterScopes*>(self)->record(status.last_publication_handle);
}

bool WriterScopes::record(dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader_, publication);
  if (!e) return false;
  std::vector<std::string> partitions;
  uint32_t n = 0;
  char** names = nullptr;
  if (e->qos && dds_qget_partition(e->qos, &n, &names)) {
    for (uint32_t i = 0; i < n; ++i) {
      partitions.emplace_back(names[i]);
      dds_free(names[i]);
    }
    dds_free(names);
  }
  dds_builtintopic_free_endpoint(e);
  const WriterScope scope = scope_of_partitions(partitions);
  std::lock_guard<std::mutex> lock(mutex_);
  if (scopes_.insert_or_assign(publication, scope).second) {
    order_.push_back(publication);
    if (order_.size() > kMaxWriters) {
      scopes_.erase(order_.front());
      order_.pop_front();
    }
  }
  return true;
}

void WriterScopes::record_all_matched() {
  std::vector<dds_instance_handle_t> handles(64);
  dds_return_t n = 0;
  while ((n = dds_get_matched_publications(reader_, handles.data(), handles.size())) >
         static_cast<dds_return_t>(handles.size()))
    handles.resize(static_cast<std::size_t>(n));
  for (dds_return_t i = 0; i < n; ++i) record(handles[i]);
}

WriterScope WriterScopes::of(dds_instance_handle_t publication) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = scopes_.find(publication); it != scopes_.end()) return it->second;
  }
  // Not seen matched (forgotten beyond the bound, or the listener not called yet): ask now.
  if (record(publication)) return of(publication);
  return WriterScope{};  // gone before it was ever recorded: it speaks for nobody
}

}  // namespace comap::dds
