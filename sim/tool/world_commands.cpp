// comap-sim generate-world: one world of the generated office family, written as a world file
// and read back by the strict world reader before the command reports success.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dds/cli_checks.h"
#include "world_generator.h"
#include "world_reader.h"
#include "world_writer.h"

namespace comap::sim {

namespace {

struct GenerateFlags {
  std::uint64_t seed = 1;
  std::string out = "world.yaml";
};

int generate(const GenerateFlags& f) {
  const WorldSpec spec = generate_world(f.seed);
  save_world(spec, f.out);
  const World world = load_world(f.out);  // the file must pass the reader it is meant for
  const WorldSpec& s = world.spec();
  std::cout << nlohmann::json{{"out", f.out},
                              {"seed", f.seed},
                              {"name", s.name},
                              {"layout", to_string(generated_layout(f.seed))},
                              {"footprint",
                               {s.footprint_max.x() - s.footprint_min.x(),
                                s.footprint_max.y() - s.footprint_min.y()}},
                              {"walls", s.walls.size()},
                              {"doors", s.doors.size()},
                              {"extinguishers", s.extinguishers.size()},
                              {"furniture", s.furniture.size()},
                              {"decals", s.decals.size()}}
                   .dump()
            << "\n";
  return 0;
}

}  // namespace

std::vector<Command> add_world_commands(CLI::App& app) {
  auto f = std::make_shared<GenerateFlags>();
  auto* gen =
      app.add_subcommand("generate-world",
                         "an office world of the generated family (layouts, doors, extinguishers, "
                         "distractors) as a world file");
  gen->add_option("--seed", f->seed, "which world of the family");
  gen->add_option("--out", f->out, "world file to write (YAML)");
  return {{gen, [f] { return generate(*f); }}};
}

}  // namespace comap::sim
