#include "process/data_files.h"

#include <filesystem>
#include <system_error>

namespace comap::process {

std::string data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path bin = ec ? std::filesystem::current_path() : exe.parent_path();
  return (bin.parent_path() / "share" / "comap").lexically_normal().string();
}

std::string data_file(const std::string& relative) {
  return (std::filesystem::path(data_dir()) / relative).string();
}

}  // namespace comap::process
