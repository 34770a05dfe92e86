#pragma once
// The configuration a participant's domain is created with: the XML profile (--dds-profile,
// else $CYCLONEDDS_URI), then what comap takes from its environment, as inline XML. Cyclone
// reads a comma-separated list of files and fragments, each adding to the ones before, so:
//   COMAP_DDS_INTERFACE=eth0           the one network interface to use, by name or address
//   COMAP_DDS_PEERS="10.0.0.1 robot2"  unicast discovery peers, any number, separated by
//                                      spaces or commas (each an address or host name)
// become <General><Interfaces><NetworkInterface name="eth0"/>...</General> and one
// <Discovery><Peers><Peer address=.../> per peer. Cyclone's own ${VAR} expansion cannot do
// either: it substitutes text inside an attribute, so it can neither make a list of elements
// nor turn autodetermine off exactly when a name is given.
//
// Values become XML attributes: anything but letters, digits and . : _ - [ ] % is refused
// with an error naming the variable, so an environment value cannot inject configuration.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace comap::dds {

// Reads an environment variable; nullptr when unset (std::getenv's contract).
using EnvLookup = std::function<const char*(const char*)>;

class CycloneConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The peers listed in COMAP_DDS_PEERS' value, in order (empty entries skipped).
std::vector<std::string> split_peers(const std::string& value);

// What to give dds_create_domain for a profile file (empty: $CYCLONEDDS_URI). Without
// COMAP_DDS_* it is "file://<profile>", or "" without a profile: Cyclone then reads
// CYCLONEDDS_URI or its defaults itself, as usual. Throws CycloneConfigError naming a
// variable with a bad value.
std::string cyclone_config(const std::string& profile_path, const EnvLookup& env);

}  // namespace comap::dds
