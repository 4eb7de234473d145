// Tracking files: parseTrackYaml on any bytes (it builds the reference: IK, paths, waypoints).
#include <cstdint>

#include "cdcr/io/track_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string dir = (cdcr::fuzz::workDir() / "paper").string();
  cdcr::fuzz::expectLoadOrReject([&] { cdcr::io::parseTrackYaml(text, dir + "/track.yaml", dir); });
  return 0;
}
