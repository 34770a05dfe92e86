// comap-stuck-reader: a hostile or suspended client for the robustness tests. It joins the
// domain with a reliable reader on one topic that keeps everything and has room for a single
// sample, and never takes: once full, it never acknowledges again. It runs until killed.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "dds/cli_options.h"
#include "dds/endpoints.h"

namespace {

using namespace comap;

dds::Qos stuck_qos() {
  dds::Qos q = dds::reliable_qos();
  dds_qset_resource_limits(q.get(), 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

template <typename T>
[[noreturn]] void hold(const dds::DomainOptions& domain) {
  dds::Participant participant(domain);
  dds::Reader<T> reader(participant, stuck_qos());
  std::printf("stuck reader on %s\n", dds::TopicTraits<T>::name);
  std::fflush(stdout);
  for (;;) pause();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"comap-stuck-reader: a reliable reader that never takes (robustness tests)"};
  dds::DomainOptions domain;
  std::string topic;
  dds::add_domain_options(app, domain);
  app.add_option("--topic", topic, "comap/map_reply | comap/scan_ack | comap/landmarks")
      ->required();
  CLI11_PARSE(app, argc, argv);
  if (topic == "comap/map_reply") hold<comap_msg_MapReply>(domain);
  if (topic == "comap/scan_ack") hold<comap_msg_ScanAck>(domain);
  if (topic == "comap/landmarks") hold<comap_msg_Landmark>(domain);
  std::fprintf(stderr, "comap-stuck-reader: unknown topic '%s'\n", topic.c_str());
  return 2;
}
