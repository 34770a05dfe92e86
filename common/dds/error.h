#pragma once
// Every Cyclone return code is checked; a failure becomes a DdsError naming what failed.
#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace comap::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Returns rc when it is not an error, else throws "<what>: <dds_strretcode(rc)>".
dds_return_t check(dds_return_t rc, const std::string& what);

}  // namespace comap::dds
