#pragma once
// A domain participant on a domain id, configured either by a Cyclone XML profile given on
// the command line (--dds-profile) or, as Cyclone users expect, by CYCLONEDDS_URI, plus the
// interface and peers from COMAP_DDS_INTERFACE and COMAP_DDS_PEERS (dds/cyclone_config.h).
#include <dds/dds.h>

#include <string>

#include "dds/entity.h"

namespace comap::dds {

struct DomainOptions {
  dds_domainid_t domain_id = 0;
  std::string profile_path;  // empty: Cyclone reads CYCLONEDDS_URI (or its defaults)
};

class Participant {
 public:
  explicit Participant(const DomainOptions& options);
  dds_entity_t get() const { return participant_.get(); }

 private:
  Entity domain_;  // only set when there is a configuration to give (cyclone_config)
  Entity participant_;
};

}  // namespace comap::dds
