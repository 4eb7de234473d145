// --set parsing: every line of the input is one key.path=value assignment, applied to the
// closed-loop scenario of Fig. 15a and to the tuning file of the FOPID study, which are then
// checked as usual.
#include <cstdint>
#include <vector>

#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/tuning_yaml.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  for (std::size_t pos = 0; pos <= text.size() && sets.size() < 8;) {
    const std::size_t nl = text.find('\n', pos);
    sets.push_back(text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos));
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  const std::string dir = (cdcr::fuzz::workDir() / "paper").string();
  cdcr::fuzz::expectLoadOrReject([&] { cdcr::io::loadScenario(dir + "/fig15a_module1.yaml", sets); });
  cdcr::fuzz::expectLoadOrReject([&] { cdcr::io::loadTuningFile(dir + "/tune_opid.yaml", sets); });
  return 0;
}
