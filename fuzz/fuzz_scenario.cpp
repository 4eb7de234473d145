// Scenario files (open- and closed-loop): parseScenarioFileYaml on any bytes, with the
// examples' robot and CSV files reachable by their relative names.
#include <cstdint>

#include "cdcr/io/scenario_yaml.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string dir = (cdcr::fuzz::workDir() / "paper").string();
  cdcr::fuzz::expectLoadOrReject([&] { cdcr::io::parseScenarioFileYaml(text, dir + "/scenario.yaml", dir); });
  return 0;
}
