#include "dds/map_client.h"

#include <unistd.h>

#include <chrono>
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

MapAnswer ask_master(const DomainOptions& domain, comap_msg_MapRequest request,
                     double timeout_seconds) {
  Participant participant(domain);
  Writer<comap_msg_MapRequest> requests(participant, reliable_qos());
  Reader<comap_msg_MapReply> replies(participant, reliable_qos());
  WaitSet waitset(participant);
  waitset.attach_data(replies.get());
  const auto deadline = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                            std::chrono::duration<double>(timeout_seconds));
  // Requests are volatile: wait until a master's reader and our reply reader are matched.
  while (requests.matched_readers() == 0 || replies.matched_writers() == 0) {
    if (Steady::now() > deadline)
      throw std::runtime_error("no comap-master answered on domain " +
                               std::to_string(domain.domain_id) + " within the timeout");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string client = random_id("query-"), id = random_id("");
  copy_bounded(request.client_id, client);
  copy_bounded(request.request_id, id);
  requests.write(request);
  ReplyAssembler assembler(client, id);
  while (!assembler.complete()) {
    if (Steady::now() > deadline) throw std::runtime_error("the master did not answer in time");
    waitset.wait(0.2);
    replies.take_each(
        [&](const comap_msg_MapReply& reply, const dds_sample_info_t&) { assembler.add(reply); });
  }
  MapAnswer answer = assembler.take();
  if (!answer.ok) throw std::runtime_error("master refused: " + answer.json);
  return answer;
}

}  // namespace comap::dds
