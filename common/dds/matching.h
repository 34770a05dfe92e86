#pragma once
// Who is matched with whom, across topics: the participant behind a sample's writer, and
// whether one of our writers already reaches a reader of that participant.
//
// Why: request/reply and scan/ack pairs are volatile. A server that answers a request before
// its reply writer has matched the requester's reply reader (discovery matches each endpoint
// on its own, in any order) writes a reply that reaches nobody.
#include <dds/dds.h>

#include <optional>

namespace comap::dds {

// The participant of the remote writer `publication` matched by `reader` (a sample's
// dds_sample_info_t::publication_handle), or nullopt when it is no longer known.
std::optional<dds_guid_t> participant_of_writer(dds_entity_t reader,
                                                dds_instance_handle_t publication);
// Whether `writer` is matched with a reader of `participant`.
bool reaches_participant(dds_entity_t writer, const dds_guid_t& participant);

}  // namespace comap::dds
