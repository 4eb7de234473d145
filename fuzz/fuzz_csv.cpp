// The CSV reader (tension tables, waypoints, calibration bench data): parseCsv on any bytes;
// what it accepts is rectangular and finite.
#include <cmath>
#include <cstdint>

#include "cdcr/io/files.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cdcr::fuzz::expectLoadOrReject([&] {
    const cdcr::io::CsvData csv = cdcr::io::parseCsv(text, "input.csv");
    if (csv.header.empty() || csv.columns.size() != csv.header.size()) __builtin_trap();
    for (const auto& c : csv.columns) {
      if (c.size() != csv.columns[0].size() || c.empty()) __builtin_trap();
      for (double v : c)
        if (!std::isfinite(v)) __builtin_trap();
    }
  });
  return 0;
}
