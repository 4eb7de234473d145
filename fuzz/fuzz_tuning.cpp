// Tuning files: loadTuningFile on any bytes written beside the examples' scenarios.
#include <cstdint>

#include "cdcr/io/tuning_yaml.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cdcr::fuzz::writeInput(data, size, "tuning_input.yaml");
  cdcr::fuzz::expectLoadOrReject([&] { cdcr::io::loadTuningFile(path); });
  return 0;
}
