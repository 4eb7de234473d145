// Campaign files: loadCampaignFile on any bytes written beside the example campaigns (so
// that their bases, ../paper/*.yaml, resolve); an accepted file's first and last points,
// and for a small campaign every point's base (checkCampaignPoints: scenario, comparison,
// tracking or tuning file) and the header.
#include <cstdint>

#include "cdcr/io/campaign.hpp"
#include "cdcr/io/tuning_yaml.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool tuning = (cdcr::io::enableTuningCampaigns(), true);  // command: tune
  (void)tuning;
  const std::string path = cdcr::fuzz::writeInput(data, size, "campaign_input.yaml", "campaigns");
  cdcr::fuzz::expectLoadOrReject([&] {
    const cdcr::io::CampaignSpec spec = cdcr::io::loadCampaignFile(path);
    const long n = cdcr::io::campaignSize(spec);
    if (n < 1) __builtin_trap();  // the loader refuses an empty campaign
    (void)cdcr::io::campaignPoint(spec, 0);
    (void)cdcr::io::campaignPoint(spec, n - 1);
    if (n <= 16) (void)cdcr::io::campaignHeader(spec, cdcr::io::checkCampaignPoints(spec));
  });
  return 0;
}
