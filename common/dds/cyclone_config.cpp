#include "dds/cyclone_config.h"

#include <cctype>

namespace comap::dds {
namespace {

bool allowed_in_attribute(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == ':' || c == '_' ||
         c == '-' || c == '[' || c == ']' || c == '%';
}

const std::string& checked(const char* variable, const std::string& value) {
  for (char c : value)
    if (!allowed_in_attribute(c))
      throw CycloneConfigError(std::string(variable) + ": '" + value +
                               "' is not an interface, address or host name (only letters, "
                               "digits and . : _ - [ ] % are allowed)");
  return value;
}

// An IPv4 address starts with a digit, an IPv6 one holds a colon; interface names do neither.
bool looks_like_address(const std::string& value) {
  return std::isdigit(static_cast<unsigned char>(value[0])) || value.find(':') != std::string::npos;
}

std::string value_of(const EnvLookup& env, const char* variable) {
  const char* value = env(variable);
  return value ? value : "";
}

}  // namespace

std::vector<std::string> split_peers(const std::string& value) {
  std::vector<std::string> peers;
  std::string current;
  for (char c : value) {
    if (c == ' ' || c == ',' || c == '\t' || c == '\n') {
      if (!current.empty()) peers.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) peers.push_back(current);
  return peers;
}

std::string cyclone_config(const std::string& profile_path, const EnvLookup& env) {
  const std::string profile = profile_path.empty() ? "" : "file://" + profile_path;
  const std::string interface = value_of(env, "COMAP_DDS_INTERFACE");
  const std::string peer_list = value_of(env, "COMAP_DDS_PEERS");
  const std::vector<std::string> peers = split_peers(peer_list);
  if (!peer_list.empty() && peers.empty())
    throw CycloneConfigError("COMAP_DDS_PEERS: set but lists no peer");
  // Nothing of comap's own: Cyclone reads the profile, or CYCLONEDDS_URI itself, as usual.
  if (interface.empty() && peers.empty()) return profile;
  std::string fragment;
  if (!interface.empty())
    fragment += std::string("<General><Interfaces><NetworkInterface ") +
                (looks_like_address(interface) ? "address" : "name") + "=\"" +
                checked("COMAP_DDS_INTERFACE", interface) + "\"/></Interfaces></General>";
  if (!peers.empty()) {
    fragment += "<Discovery><Peers>";
    for (const std::string& peer : peers)
      fragment += "<Peer address=\"" + checked("COMAP_DDS_PEERS", peer) + "\"/>";
    fragment += "</Peers></Discovery>";
  }
  const std::string base = profile.empty() ? value_of(env, "CYCLONEDDS_URI") : profile;
  return base.empty() ? fragment : base + "," + fragment;
}

}  // namespace comap::dds
