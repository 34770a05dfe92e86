#pragma once
// A test's own scratch directory: <TempDir>/comap-<tag>-<pid>-<test name>, emptied when made and
// removed when it goes, unless its test (or, for a directory shared by a suite, the suite) has
// failed: then it stays for the post-mortem and its path is printed. Without the removal every
// run of the integration tests left its stores, logs and outboxes behind (gigabytes in /tmp
// after a few days of runs).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

namespace comap::testing_support {

class ScratchDir {
 public:
  enum class Owner { kTest, kSuite };

  explicit ScratchDir(const std::string& tag, Owner owner = Owner::kTest) : owner_(owner) {
    std::string name = "comap-" + tag + "-" + std::to_string(::getpid());
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        info && owner == Owner::kTest)
      name += std::string("-") + info->name();
    for (char& c : name)
      if (c == '/') c = '_';  // a parametrized test's name holds its index after a slash
    path_ = std::filesystem::path(::testing::TempDir()) / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    if (failed()) {
      std::cerr << "kept for the post-mortem: " << path_.string() << "\n";
      return;
    }
    std::error_code ignored;  // a directory already gone, or busy, must not end the run
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  bool failed() const {
    if (owner_ == Owner::kTest) return ::testing::Test::HasFailure();
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    return suite == nullptr || suite->Failed();
  }

  Owner owner_;
  std::filesystem::path path_;
};

}  // namespace comap::testing_support
