#include "dds/participant.h"

#include <cstdlib>
#include <fstream>

#include "dds/cyclone_config.h"
#include "dds/error.h"

namespace comap::dds {

Participant::Participant(const DomainOptions& options) {
  if (!options.profile_path.empty() && !std::ifstream(options.profile_path))
    throw std::runtime_error("DDS profile '" + options.profile_path + "' cannot be read");
  const std::string config = cyclone_config(options.profile_path, std::getenv);
  if (!config.empty()) {
    domain_ = Entity(check(
        dds_create_domain(options.domain_id, config.c_str()),
        "creating DDS domain " + std::to_string(options.domain_id) + " from profile " + config));
  }
  participant_ =
      Entity(check(dds_create_participant(options.domain_id, nullptr, nullptr),
                   "creating DDS participant on domain " + std::to_string(options.domain_id)));
}

}  // namespace comap::dds
