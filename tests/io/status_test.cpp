// The words the result files use for the library's statuses (io/status.hpp): part of the
// file formats (docs/cli.md), so fixed here.
#include "cdcr/io/status.hpp"

#include <gtest/gtest.h>

namespace cdcr {
namespace {

TEST(StatusText, EveryStatusHasItsWord) {
  EXPECT_EQ(io::toString(RunStatus::Ok), "ok");
  EXPECT_EQ(io::toString(RunStatus::Diverged), "diverged");
  EXPECT_EQ(io::toString(RunStatus::Failed), "failed");
  EXPECT_EQ(io::toString(SweepStatus::Ok), "ok");
  EXPECT_EQ(io::toString(SweepStatus::NotConverged), "not_converged");
  EXPECT_EQ(io::toString(SweepStatus::Unstable), "unstable");
  EXPECT_EQ(io::toString(SweepStatus::Multiple), "multiple");
  EXPECT_EQ(io::toString(tuning::StopReason::Generations), "generations");
  EXPECT_EQ(io::toString(tuning::StopReason::Evaluations), "evaluations");
  EXPECT_EQ(io::toString(tuning::StopReason::WallTime), "wall_time");
  EXPECT_EQ(io::toString(tuning::StopReason::Interrupted), "interrupted");
}

}  // namespace
}  // namespace cdcr
