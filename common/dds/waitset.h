#pragma once
// A waitset over readers plus a guard condition, so another thread (the signal watcher) can
// wake the process for a clean shutdown.
#include <dds/dds.h>

#include <vector>

#include "dds/entity.h"
#include "dds/participant.h"

namespace comap::dds {

class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  // Wake when `reader` has data.
  void attach_data(dds_entity_t reader);
  // Blocks up to timeout_seconds; returns the number of triggered entities (0: timeout).
  int wait(double timeout_seconds);
  // Wakes wait() from any thread.
  void wake();

 private:
  Entity waitset_;
  Entity guard_;
  std::vector<Entity> conditions_;
};

}  // namespace comap::dds
