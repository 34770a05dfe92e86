#include "import_3dtk_log.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#include "dds/scan_log.h"
#include "import_3dtk.h"
#include "time/stamp.h"

namespace comap::sim {

namespace fs = std::filesystem;

std::vector<std::string> list_3dtk_scans(const std::string& dir) {
  if (!fs::is_directory(dir)) throw slave::Import3dtkError(dir + ": not a directory");
  static const std::regex name("scan([0-9]+)\\.3d");
  std::vector<std::pair<long, std::string>> found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string file = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(file, m, name))
      found.emplace_back(std::stol(m[1].str()), entry.path().string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

std::vector<Imported3dtkScan> import_3dtk_log(const std::string& dir, const std::string& log_path,
                                              slave::ScanProcessor& processor,
                                              const Import3dtkLogOptions& options) {
  const std::vector<std::string> files = list_3dtk_scans(dir);
  if (files.empty()) throw slave::Import3dtkError(dir + ": no scanNNN.3d files");
  std::vector<Imported3dtkScan> out;
  const std::string partial = log_path + ".partial";
  try {
    dds::ScanLogWriter log(partial);
    for (std::size_t i = 0; i < files.size(); ++i) {
      slave::Scan3dtk imported = slave::load_3dtk_scan(files[i]);
      if (!imported.T_world_robot_odometry)
        throw slave::Import3dtkError(files[i] + ": no .pose file beside it");
      scan::ScanRecord record;
      record.robot_id = options.robot_id;
      record.seq = static_cast<std::uint32_t>(i);
      record.stamp = from_nanoseconds(
          options.epoch_ns + std::llround(static_cast<double>(i) * options.scan_interval * 1e9));
      record.T_world_robot = *imported.T_world_robot_odometry;
      record.T_robot_sensor = imported.T_robot_sensor;
      record.image = std::move(imported.image);
      processor.process(record, nullptr);
      log.write(record);
      out.push_back({files[i], record.image.rows, record.image.cols, imported.fit.valid_points,
                     imported.fit.rms_residual_m});
    }
    log.close();
  } catch (...) {
    std::error_code ignored;
    fs::remove(partial, ignored);  // no half-written log left behind
    throw;
  }
  fs::rename(partial, log_path);
  return out;
}

}  // namespace comap::sim
