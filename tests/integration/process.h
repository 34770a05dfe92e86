#pragma once
// Real processes for integration tests: spawn a comap binary with its output in a file, wait
// with a deadline, signal it; anything still running is killed when the handle dies, so a
// failing test leaves no orphans. Plus a DDS domain id reserved for one test at a time.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace comap::testing_support {

inline std::string bin(const std::string& name) { return std::string(COMAP_BIN_DIR) + "/" + name; }
inline std::string source_path(const std::string& rel) {
  return std::string(COMAP_SOURCE_ROOT) + "/" + rel;
}

class ChildProcess {
 public:
  // How the process starts. A background job of a non-interactive shell script starts with
  // SIGINT and SIGQUIT ignored; `as_background_job` reproduces that.
  struct Start {
    bool as_background_job = false;
  };
  ChildProcess(std::vector<std::string> argv, const std::string& output_path)
      : ChildProcess(std::move(argv), output_path, Start{}) {}
  ChildProcess(std::vector<std::string> argv, const std::string& output_path, Start start)
      : output_path_(output_path) {
    struct sigaction ignore = {}, old_int = {}, old_quit = {};
    ignore.sa_handler = SIG_IGN;
    if (start.as_background_job) {
      sigaction(SIGINT, &ignore, &old_int);  // inherited by the child, restored below
      sigaction(SIGQUIT, &ignore, &old_quit);
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (start.as_background_job) {
      sigaction(SIGINT, &old_int, nullptr);
      sigaction(SIGQUIT, &old_quit, nullptr);
    }
    if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      wait_for(std::chrono::seconds(10));
    }
  }

  bool running() { return !status_ && !poll(); }
  void signal(int sig) { ::kill(pid_, sig); }
  pid_t pid() const { return pid_; }
  // Waits until the output holds `text` (true) or the process ended or the time is up.
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (output().find(text) == std::string::npos) {
      if (!running() || std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }
  // The exit status (or 128 + signal), or nullopt if it did not end in time.
  std::optional<int> wait_for(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!status_) {
      if (poll()) break;
      if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return status_;
  }
  std::string output() const {
    std::ifstream in(output_path_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  bool poll() {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string output_path_;
};

// comap-query --settled as the tests ask it: mapping runs about a scan a second on an idle
// machine and several times slower beside a parallel test run (a settle timeout of 30 s was
// seen to pass with 6 scans to go), so the wait for the mapping backlog is generous; run()
// takes kSettledRunTimeout for such a query.
inline constexpr int kSettleSeconds = 240;
inline constexpr std::chrono::seconds kSettledRunTimeout{kSettleSeconds + 30};
inline std::vector<std::string> settled_flags() {
  return {"--settled", "--timeout", std::to_string(kSettleSeconds)};
}

// Runs a command to completion and returns (exit status, output).
inline std::pair<int, std::string> run(std::vector<std::string> argv,
                                       const std::string& output_path,
                                       std::chrono::seconds timeout = std::chrono::seconds(60)) {
  ChildProcess p(std::move(argv), output_path);
  const auto rc = p.wait_for(timeout);
  return {rc ? *rc : -1, p.output()};
}

// A DDS domain id held (by a lock file) for this test's lifetime, so parallel tests never
// share a domain.
class ReservedDomain {
 public:
  ReservedDomain() {
    const int start = static_cast<int>(getpid() % 200);
    for (int k = 0; k < 200; ++k) {
      const int domain = 10 + (start + k) % 200;
      const std::string path = "/tmp/comap-test-domain-" + std::to_string(domain) + ".lock";
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT, 0666);
      if (fd < 0) continue;
      if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
        fd_ = fd;
        domain_ = domain;
        return;
      }
      ::close(fd);
    }
    throw std::runtime_error("no free DDS domain id for this test");
  }
  ~ReservedDomain() {
    if (fd_ >= 0) ::close(fd_);
  }
  int id() const { return domain_; }
  std::vector<std::string> flags() const {
    return {"--domain", std::to_string(domain_), "--dds-profile",
            source_path("deployments/cyclone/loopback.xml")};
  }

 private:
  int fd_ = -1;
  int domain_ = 0;
};

}  // namespace comap::testing_support
