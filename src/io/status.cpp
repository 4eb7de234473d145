#include "cdcr/io/status.hpp"

namespace cdcr::io {

std::string toString(RunStatus status) {
  switch (status) {
    case RunStatus::Ok: return "ok";
    case RunStatus::Diverged: return "diverged";
    case RunStatus::Failed: return "failed";
    case RunStatus::Interrupted: return "interrupted";
  }
  return "?";
}

std::string toString(SweepStatus status) {
  switch (status) {
    case SweepStatus::Ok: return "ok";
    case SweepStatus::NotConverged: return "not_converged";
    case SweepStatus::OutOfRange: return "out_of_range";
    case SweepStatus::Unstable: return "unstable";
    case SweepStatus::Multiple: return "multiple";
  }
  return "?";
}

std::string toString(tuning::StopReason reason) {
  switch (reason) {
    case tuning::StopReason::Generations: return "generations";
    case tuning::StopReason::Evaluations: return "evaluations";
    case tuning::StopReason::WallTime: return "wall_time";
    case tuning::StopReason::Interrupted: return "interrupted";
  }
  return "?";
}

}  // namespace cdcr::io
