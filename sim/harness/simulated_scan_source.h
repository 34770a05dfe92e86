#pragma once
// The simulated slave as a scan source for the slave node (slave/node/scan_source.h): the
// scans one robot of a scenario takes at its stations, simulated live (RoSi, camera) and
// processed as the slave does (texture, features, mesh recipe). What comap-sim slave runs.
#include <string>
#include <vector>

#include "scan_processor.h"
#include "scan_source.h"
#include "scenario.h"
#include "time/stamp.h"
#include "world.h"

namespace comap::sim {

class SimulatedScanSource : public slave::ScanSource {
 public:
  // Throws config::ConfigError for a bad scenario or models file, std::out_of_range for a
  // robot the scenario does not have.
  SimulatedScanSource(const std::string& scenario_path, const std::string& robot_id,
                      const std::string& feature_models_path);
  std::optional<slave::OutgoingScan> next() override;
  std::size_t total() const override { return stations_.size(); }

 private:
  slave::ScanProcessor processor_;
  Scenario scenario_;
  World world_;
  RobotSpec robot_;
  std::vector<Station> stations_;
  Stamp start_;
  std::size_t index_ = 0;
};

}  // namespace comap::sim
