#pragma once
// What every slave process does around its node, shared by comap-slave (a log replay or, on
// a robot, its scanner) and comap-sim slave (the simulated scanner): the same flags, the
// same shutdown on SIGINT/SIGTERM, the same report and exit status.
#include <CLI/CLI.hpp>

#include "dds/cli_checks.h"
#include "dds/cli_options.h"
#include "dds/shutdown.h"
#include "slave_node.h"

namespace comap::slave {

inline void add_slave_flags(CLI::App& app, SlaveNodeOptions& options, std::string& report_path) {
  dds::add_domain_options(app, options.domain);
  app.add_option("--id", options.robot_id, "robot id")->required();
  app.add_option("--outbox", options.outbox_path,
                 "durable outbox (SQLite file): each scan is kept here from before it is sent "
                 "until the master acknowledges it, and what a stopped or killed slave left "
                 "pending is sent first when it starts again with the same file (default: "
                 "comap-outbox-<id>.db in the working directory)");
  app.add_option("--rate", options.rate_hz, "scans per second (default: unpaced)")
      ->check(cli::finite_non_negative());
  app.add_option("--start-delay", options.start_delay_s,
                 "seconds between joining the domain and taking the first scan (a mission start; "
                 "what an earlier run left in the outbox is sent at once)")
      ->check(cli::finite_non_negative());
  app.add_option("--window", options.window, "scans in flight before waiting for acknowledgements")
      ->check(cli::finite_positive());
  app.add_option_function<double>(
         "--resend-after",
         [&options](double s) {
           options.resend.first_interval =
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                   std::chrono::duration<double>(s));
         },
         "send a scan again when unacknowledged for this many seconds (default 30; doubles "
         "per resend, up to 120)")
      ->check(cli::finite_positive());
  app.add_flag("--exit-when-done", options.exit_when_done,
               "exit once every scan is acknowledged (default: keep sending status until SIGINT)");
  app.add_option("--mesh-edge-factor", options.triangulation.edge_factor,
                 "triangulation: allowed stretch of the point spacing (see row_triangulation.h)")
      ->check(cli::finite_range(1.0, 50.0));
  app.add_option("--report", report_path, "write a JSON summary of the acknowledgements here");
}

// Runs a node over `source` until done or signalled; writes the report when report_path is not
// empty. Returns the process's exit status: 0, or 3 when the master rejected a scan.
int run_slave_process(const SlaveNodeOptions& options, ScanSource& source,
                      const std::string& report_path, dds::ShutdownSignal& shutdown);

}  // namespace comap::slave
