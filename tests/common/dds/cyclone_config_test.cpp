#include "dds/cyclone_config.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace comap::dds {
namespace cyclone_config_test {

// An environment of its own for each case (the process's is left alone).
EnvLookup env(std::map<std::string, std::string> vars) {
  return [vars = std::move(vars)](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST(CycloneConfig, WithoutComapVariablesCycloneReadsTheProfileOrItsOwnEnvironment) {
  EXPECT_EQ(cyclone_config("/p/lan.xml", env({})), "file:///p/lan.xml");
  // No profile: "" (Cyclone reads CYCLONEDDS_URI itself, expanding it as it always does).
  EXPECT_EQ(cyclone_config("", env({{"CYCLONEDDS_URI", "file:///x.xml"}})), "");
}

TEST(CycloneConfig, TheInterfaceVariableNamesTheOneInterfaceByNameOrAddress) {
  EXPECT_EQ(cyclone_config("/p/unicast.xml", env({{"COMAP_DDS_INTERFACE", "wlan0"}})),
            "file:///p/unicast.xml,<General><Interfaces><NetworkInterface name=\"wlan0\"/>"
            "</Interfaces></General>");
  EXPECT_EQ(cyclone_config("/p/lan.xml", env({{"COMAP_DDS_INTERFACE", "10.1.2.3"}})),
            "file:///p/lan.xml,<General><Interfaces><NetworkInterface address=\"10.1.2.3\"/>"
            "</Interfaces></General>");
}

TEST(CycloneConfig, ThePeersVariableTakesAnyNumberOfPeers) {
  std::string list, expected;
  for (int i = 1; i <= 12; ++i) {
    list += (i % 2 ? " " : ", ") + ("10.0.0." + std::to_string(i));
    expected += "<Peer address=\"10.0.0." + std::to_string(i) + "\"/>";
  }
  list += " robot-13.lan";
  expected += "<Peer address=\"robot-13.lan\"/>";
  EXPECT_EQ(split_peers(list).size(), 13u);
  EXPECT_EQ(cyclone_config("/p/unicast.xml", env({{"COMAP_DDS_PEERS", list}})),
            "file:///p/unicast.xml,<Discovery><Peers>" + expected + "</Peers></Discovery>");
}

TEST(CycloneConfig, WithoutAProfileTheFragmentFollowsCycloneddsUri) {
  EXPECT_EQ(
      cyclone_config("", env({{"CYCLONEDDS_URI", "file:///x.xml"}, {"COMAP_DDS_PEERS", "h1"}})),
      "file:///x.xml,<Discovery><Peers><Peer address=\"h1\"/></Peers></Discovery>");
  EXPECT_EQ(cyclone_config("", env({{"COMAP_DDS_PEERS", "h1"}})),
            "<Discovery><Peers><Peer address=\"h1\"/></Peers></Discovery>");
}

// One case per refusal: each names the variable.
TEST(CycloneConfig, RefusesAValueThatWouldInjectXml) {
  try {
    cyclone_config("/p.xml", env({{"COMAP_DDS_PEERS", "h1 h2\"/><Tracing"}}));
    FAIL() << "no error";
  } catch (const CycloneConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("COMAP_DDS_PEERS"), std::string::npos) << e.what();
  }
  try {
    cyclone_config("/p.xml", env({{"COMAP_DDS_INTERFACE", "eth0\"/>"}}));
    FAIL() << "no error";
  } catch (const CycloneConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("COMAP_DDS_INTERFACE"), std::string::npos) << e.what();
  }
}

TEST(CycloneConfig, RefusesAPeerListWithoutPeers) {
  EXPECT_THROW(cyclone_config("/p.xml", env({{"COMAP_DDS_PEERS", " , "}})), CycloneConfigError);
}

}  // namespace cyclone_config_test
}  // namespace comap::dds
