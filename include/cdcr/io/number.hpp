// The one parser of numbers written by people: YAML scalars, CSV cells and command-line
// values all go through it, so every input accepts the same spellings and every rejection
// reads the same.
#pragma once

#include <string>
#include <string_view>

namespace cdcr::io {

enum class NumberStatus {
  Ok,
  NotANumber,  ///< not of the form [+-]digits[.digits][e[+-]digits]
  NotFinite,   ///< inf, nan or beyond the double range (1e999)
  NotWhole,    ///< parseWholeNumber: a fraction or exponent, or beyond the range of long
};

/// A decimal number: optional sign, digits with an optional fraction and exponent ("2",
/// "-0.5", "+1e-3", ".5"); nothing else (no spaces, no hexadecimal, no "inf" or "nan").
/// Values too small for a double round to a subnormal or zero, as in C; too large ones are
/// NotFinite. `out` is written only on Ok.
NumberStatus parseNumber(std::string_view text, double& out);

/// A whole number in decimal: optional sign and digits only ("3", "-12").
NumberStatus parseWholeNumber(std::string_view text, long& out);

/// The message for a status other than Ok: "expected a number, got 'abc'", "expected a finite
/// number, got 1e999", "expected a whole number, got '2.5'".
std::string numberProblem(NumberStatus status, std::string_view text);

}  // namespace cdcr::io
