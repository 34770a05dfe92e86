#include "dds/map_client.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "dds/bounded_string.h"
#include "dds/endpoints.h"
#include "dds/waitset.h"

namespace comap::dds {

namespace {

using Steady = std::chrono::steady_clock;

std::string random_id(const char* prefix) {
  std::random_device rd;
  char id[64];
  std::snprintf(id, sizeof id, "%s%d-%08x%08x", prefix, static_cast<int>(getpid()), rd(), rd());
  return id;
}

}  // namespace

struct MapClient::Endpoints {
  explicit Endpoints(const DomainOptions& domain)
      : participant(domain),
        requests(participant, reliable_qos()),
        replies(participant, reliable_qos()),
        waitset(participant) {
    waitset.attach_data(replies.get());
  }
  Participant participant;
  Writer<comap_msg_MapRequest> requests;
  Reader<comap_msg_MapReply> replies;
  WaitSet waitset;
};

MapClient::MapClient(const DomainOptions& domain)
    : domain_(domain), endpoints_(std::make_unique<Endpoints>(domain)) {}

MapClient::~MapClient() = default;

MapAnswer MapClient::ask(comap_msg_MapRequest request, double timeout_seconds) {
  Endpoints& e = *endpoints_;
  const auto deadline = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                            std::chrono::duration<double>(timeout_seconds));
  // Requests are volatile: wait until a master's reader and our reply reader are matched.
  while (e.requests.matched_readers() == 0 || e.replies.matched_writers() == 0) {
    if (Steady::now() > deadline)
      throw std::runtime_error("no comap-master answered on domain " +
                               std::to_string(domain_.domain_id) + " within the timeout");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string client = random_id("query-"), id = random_id("");
  copy_bounded(request.client_id, client);
  copy_bounded(request.request_id, id);
  e.requests.write(request);
  ReplyAssembler assembler(client, id);
  while (!assembler.complete()) {
    if (Steady::now() > deadline) throw std::runtime_error("the master did not answer in time");
    e.waitset.wait(0.2);
    e.replies.take_each(
        [&](const comap_msg_MapReply& reply, const dds_sample_info_t&) { assembler.add(reply); });
  }
  MapAnswer answer = assembler.take();
  if (!answer.ok) throw std::runtime_error("master refused: " + answer.json);
  return answer;
}

MapAnswer MapClient::settled_stats(double timeout_seconds) {
  const auto start = Steady::now();
  const auto left = [&] {
    return timeout_seconds - std::chrono::duration<double>(Steady::now() - start).count();
  };
  for (;;) {
    comap_msg_MapRequest request{};
    request.query = comap_msg_QUERY_STATS;
    MapAnswer answer = ask(request, std::max(left(), 0.001));
    const auto stats = nlohmann::json::parse(answer.json, nullptr, false);
    const auto node = stats.is_object() ? stats.find("node") : stats.end();
    std::uint64_t backlog = 0;
    if (node != stats.end() && node->is_object()) {
      const auto it = node->find("mapping_backlog");
      if (it != node->end() && it->is_number_unsigned()) backlog = it->get<std::uint64_t>();
    }
    if (backlog == 0) return answer;
    if (left() <= 0.1)
      throw std::runtime_error("the master's mapping backlog (" + std::to_string(backlog) +
                               " scans) did not empty within the timeout");
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
}

MapAnswer ask_master(const DomainOptions& domain, comap_msg_MapRequest request,
                     double timeout_seconds) {
  return MapClient(domain).ask(request, timeout_seconds);
}

}  // namespace comap::dds
