// The library's error for bad input: a value in a robot, scenario, controller, tuning or
// tracking description (or an option) that is malformed or non-physical. The command line
// reports it with exit code 2; Python raises it as a ValueError.
//
// A std::invalid_argument that is not an InvalidParameter means a function was called with
// arguments that do not fit each other (wrong vector sizes, a workspace built for another
// robot): a caller's error, which the command line reports as an internal error (docs/cli.md).
#pragma once

#include <stdexcept>
#include <string>

namespace cdcr {

class InvalidParameter : public std::invalid_argument {
 public:
  /// A message that names the field itself, e.g. "modules[1].mass: must be > 0, got -1".
  explicit InvalidParameter(const std::string& message) : std::invalid_argument(message) {}
  /// The field's key path (e.g. `budget.generations`) and what is wrong with its value:
  /// what() is "<key>: <problem>".
  InvalidParameter(const std::string& key, const std::string& problem)
      : std::invalid_argument(key + ": " + problem), key_(key), problem_(problem) {}

  /// The key path given to the constructor; empty when the message names the field itself.
  const std::string& key() const { return key_; }
  /// What is wrong with the value (what() without the key); empty without a key.
  const std::string& problem() const { return problem_; }

 private:
  std::string key_, problem_;
};

}  // namespace cdcr
