#include "dds/matching.h"

#include <cstring>
#include <vector>

namespace comap::dds {

std::optional<dds_guid_t> participant_of_writer(dds_entity_t reader,
                                                dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, publication);
  if (!endpoint) return std::nullopt;
  const dds_guid_t participant = endpoint->participant_key;
  dds_builtintopic_free_endpoint(endpoint);
  return participant;
}

bool reaches_participant(dds_entity_t writer, const dds_guid_t& participant) {
  std::vector<dds_instance_handle_t> readers(16);
  for (;;) {
    const dds_return_t n = dds_get_matched_subscriptions(writer, readers.data(), readers.size());
    if (n < 0) return false;
    if (static_cast<std::size_t>(n) <= readers.size()) {
      readers.resize(static_cast<std::size_t>(n));
      break;
    }
    readers.resize(static_cast<std::size_t>(n));  // more than room: ask again with enough
  }
  for (const dds_instance_handle_t r : readers) {
    dds_builtintopic_endpoint_t* endpoint = dds_get_matched_subscription_data(writer, r);
    if (!endpoint) continue;
    const bool same =
        std::memcmp(endpoint->participant_key.v, participant.v, sizeof participant.v) == 0;
    dds_builtintopic_free_endpoint(endpoint);
    if (same) return true;
  }
  return false;
}

}  // namespace comap::dds
