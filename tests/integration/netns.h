#pragma once
// Two "hosts" for integration tests: network namespaces A (10.77.0.1) and B (10.77.0.2)
// joined by a veth pair, made with `ip` and removed when the handle dies, so no traffic
// leaves the test. Processes run in either with `on`; `set_link` takes one end of the pair
// down and up again (a network partition between the hosts). Needs root and ip netns: ok()
// is false, with error() saying why, where they cannot be made.
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include "integration/process.h"

namespace comap::testing_support {

class TwoHosts {
 public:
  // Output of the `ip` commands goes to <log_dir>/netns.log.
  explicit TwoHosts(const std::string& log_dir) : log_(log_dir + "/netns.log") {
    const std::string tag = std::to_string(getpid());
    a_ = "comap-a-" + tag;
    b_ = "comap-b-" + tag;
    veth_a_ = "cva" + tag;
    veth_b_ = "cvb" + tag;
    remove();
    ok_ = ip({"netns", "add", a_}) && ip({"netns", "add", b_}) &&
          ip({"link", "add", veth_a_, "netns", a_, "type", "veth", "peer", "name", veth_b_, "netns",
              b_}) &&
          ip({"-n", a_, "addr", "add", "10.77.0.1/24", "dev", veth_a_}) &&
          ip({"-n", b_, "addr", "add", "10.77.0.2/24", "dev", veth_b_}) &&
          ip({"-n", a_, "link", "set", veth_a_, "up"}) &&
          ip({"-n", b_, "link", "set", veth_b_, "up"}) &&
          ip({"-n", a_, "link", "set", "lo", "up"}) && ip({"-n", b_, "link", "set", "lo", "up"});
  }
  ~TwoHosts() { remove(); }
  TwoHosts(const TwoHosts&) = delete;
  TwoHosts& operator=(const TwoHosts&) = delete;
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

  // argv run in host A or B with the given environment variables set.
  std::vector<std::string> on(bool host_a, const std::vector<std::string>& env,
                              const std::vector<std::string>& argv) const {
    std::vector<std::string> out = {kIp, "netns", "exec", host_a ? a_ : b_, "/usr/bin/env"};
    out.insert(out.end(), env.begin(), env.end());
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }
  const std::string& veth(bool host_a) const { return host_a ? veth_a_ : veth_b_; }

  // Host A's or B's end of the pair down or up again: down, nothing passes either way (the
  // other end loses its carrier but stays up, so its host still reaches itself); false when
  // `ip` failed (error() says why).
  bool set_link(bool host_a, bool up) {
    return ip(
        {"-n", host_a ? a_ : b_, "link", "set", host_a ? veth_a_ : veth_b_, up ? "up" : "down"});
  }

 private:
  static constexpr const char* kIp = "/usr/sbin/ip";
  bool ip(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {kIp};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto [rc, out] = run(argv, log_, std::chrono::seconds(10));
    if (rc != 0) {
      error_ = "ip";
      for (const auto& a : args) error_ += " " + a;
      error_ += ": " + out;
    }
    return rc == 0;
  }
  void remove() {
    for (const auto& ns : {a_, b_}) run({kIp, "netns", "del", ns}, log_, std::chrono::seconds(10));
  }

  std::string log_;
  std::string a_, b_, veth_a_, veth_b_;
  bool ok_ = false;
  std::string error_;
};

}  // namespace comap::testing_support
