#include "dds/participant.h"

#include <fstream>

#include "dds/error.h"

namespace comap::dds {

Participant::Participant(const DomainOptions& options) {
  if (!options.profile_path.empty()) {
    if (!std::ifstream(options.profile_path))
      throw std::runtime_error("DDS profile '" + options.profile_path + "' cannot be read");
    const std::string uri = "file://" + options.profile_path;
    domain_ = Entity(check(dds_create_domain(options.domain_id, uri.c_str()),
                           "creating DDS domain " + std::to_string(options.domain_id) +
                               " from profile " + options.profile_path));
  }
  participant_ =
      Entity(check(dds_create_participant(options.domain_id, nullptr, nullptr),
                   "creating DDS participant on domain " + std::to_string(options.domain_id)));
}

}  // namespace comap::dds
