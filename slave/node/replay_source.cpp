#include "replay_source.h"

namespace comap::slave {

ReplaySource::ReplaySource(const std::string& path)
    : total_(dds::count_scans(path)), reader_(path) {}

std::optional<OutgoingScan> ReplaySource::next() {
  OutgoingScan out;
  out.sample = reader_.next();
  if (!out.sample) return std::nullopt;
  return out;
}

}  // namespace comap::slave
