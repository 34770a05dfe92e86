#pragma once
// The DDS flags every comap process takes, so they read the same everywhere.
#include <CLI/CLI.hpp>

#include "dds/participant.h"

namespace comap::dds {

inline void add_domain_options(CLI::App& app, DomainOptions& options) {
  app.add_option("--domain", options.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--dds-profile", options.profile_path,
                 "Cyclone DDS XML profile (default: $CYCLONEDDS_URI or Cyclone's defaults)")
      ->check(CLI::ExistingFile);
}

}  // namespace comap::dds
