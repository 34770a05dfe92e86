#include "simulated_scan_source.h"

#include "feature_model.h"
#include "simulated_slave.h"

namespace comap::sim {

SimulatedScanSource::SimulatedScanSource(const std::string& scenario_path,
                                         const std::string& robot_id,
                                         const std::string& feature_models_path)
    : processor_(slave::load_feature_models(feature_models_path),
                 slave::SlaveCamera::above_scanner()),
      scenario_(load_scenario(scenario_path)),
      world_(load_scenario_world(scenario_)),
      robot_(scenario_.robot(robot_id)),
      stations_(robot_stations(scenario_, robot_)),
      start_(comap::now()) {}

std::optional<slave::OutgoingScan> SimulatedScanSource::next() {
  if (index_ >= stations_.size()) return std::nullopt;
  const auto seq = static_cast<std::uint32_t>(index_);
  const scan::ScanRecord record = simulate_station_scan(
      scenario_, world_, robot_, stations_[index_++], seq, start_, processor_);
  slave::OutgoingScan out;
  out.wire = std::make_unique<dds::WireScan>(record);
  return out;
}

}  // namespace comap::sim
