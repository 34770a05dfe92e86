// A landmark knowledge file (comap-master --knowledge) through parse_knowledge; what it
// parsed is then written back (knowledge_to_yaml, what comap-sim learn writes) and must read
// again: a file the learner writes that the master refuses would be a finding too.
#include "fuzz_config.h"
#include "landmarks/landmark_knowledge_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace lm = comap::master::landmarks;
  return comap::fuzz::parse_config(data, size, [](const std::string& text) {
    const lm::LandmarkKnowledge k = lm::parse_knowledge(text, comap::fuzz::kSource);
    const std::string written = lm::knowledge_to_yaml(k);
    try {
      const lm::LandmarkKnowledge again = lm::parse_knowledge(written, "written.yaml");
      if (again.classes.size() != k.classes.size()) {
        std::fprintf(stderr, "knowledge_to_yaml lost classes\n");
        std::abort();
      }
    } catch (const comap::config::ConfigError& e) {
      std::fprintf(stderr, "knowledge_to_yaml wrote what parse_knowledge refuses: %s\n%s\n",
                   e.what(), written.c_str());
      std::abort();
    }
  });
}
