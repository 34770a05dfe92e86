#include "slave_process.h"

#include <spdlog/spdlog.h>

#include <fstream>

namespace comap::slave {

int run_slave_process(const SlaveNodeOptions& options, ScanSource& source,
                      const std::string& report_path, dds::ShutdownSignal& shutdown) {
  SlaveNode node(options);
  const auto stop_on_signal = shutdown.on_request([&] { node.stop(); });
  const SlaveReport report = node.run(source);
  if (!report_path.empty()) {
    std::ofstream out(report_path);
    out << report.to_json().dump() << "\n";
    if (!out) spdlog::error("{}: cannot write report {}", options.robot_id, report_path);
  }
  return report.rejected > 0 ? 3 : 0;
}

}  // namespace comap::slave
