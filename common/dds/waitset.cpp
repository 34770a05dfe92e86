#include "dds/waitset.h"

#include "dds/error.h"

namespace comap::dds {

WaitSet::WaitSet(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.get()), "creating waitset")),
      guard_(check(dds_create_guardcondition(participant.get()), "creating guard condition")) {
  check(dds_waitset_attach(waitset_.get(), guard_.get(), guard_.get()),
        "attaching guard condition");
}

void WaitSet::attach_data(dds_entity_t reader) {
  Entity condition(
      check(dds_create_readcondition(reader, DDS_ANY_STATE), "creating read condition"));
  check(dds_waitset_attach(waitset_.get(), condition.get(), reader), "attaching read condition");
  conditions_.push_back(std::move(condition));
}

int WaitSet::wait(double timeout_seconds) {
  return check(dds_waitset_wait(waitset_.get(), nullptr, 0,
                                static_cast<dds_duration_t>(timeout_seconds * 1e9)),
               "waiting on waitset");
}

void WaitSet::wake() { check(dds_set_guardcondition(guard_.get(), true), "triggering guard"); }

}  // namespace comap::dds
