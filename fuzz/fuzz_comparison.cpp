// Comparison files: loadComparisonFile on any bytes written beside the examples' scenarios
// (it loads every scenario with every controller's overrides).
#include <cstdint>

#include "cdcr/io/comparison.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cdcr::fuzz::writeInput(data, size, "comparison_input.yaml");
  cdcr::fuzz::expectLoadOrReject([&] { cdcr::io::loadComparisonFile(path); });
  return 0;
}
