#include "cdcr/io/number.hpp"

#include <fmt/format.h>
#include <locale.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

#include "cdcr/io/input_file.hpp"

namespace cdcr::io {
namespace {

// [+-] (digits [. digits*] | . digits) [(e|E) [+-] digits]
bool decimalSyntax(std::string_view s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  auto digits = [&] {
    const std::size_t start = i;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i;
    return i - start;
  };
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mant = digits();
  if (i < n && s[i] == '.') {
    ++i;
    mant += digits();
  }
  if (mant == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == n;
}

}  // namespace

NumberStatus parseNumber(std::string_view text, double& out) {
  if (!decimalSyntax(text)) {
    // The spellings of infinity and NaN (YAML's .inf/.nan, C's inf/nan) are numbers, but not finite ones.
    std::string t(text);
    for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
    if (t == ".inf" || t == "inf" || t == "infinity" || t == ".nan" || t == "nan") return NumberStatus::NotFinite;
    return NumberStatus::NotANumber;
  }
  const char* begin = text.data() + (text[0] == '+' ? 1 : 0);  // from_chars takes no '+'
  const char* end = text.data() + text.size();
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod in the C locale tells which (and gives C's rounding).
    static const locale_t c_locale = ::newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(nullptr));
    const std::string copy(begin, end);
    v = ::strtod_l(copy.c_str(), nullptr, c_locale);
  } else if (ec != std::errc() || ptr != end) {
    return NumberStatus::NotANumber;
  }
  if (!std::isfinite(v)) return NumberStatus::NotFinite;
  out = v;
  return NumberStatus::Ok;
}

NumberStatus parseWholeNumber(std::string_view text, long& out) {
  double ignored = 0.0;
  const char* begin = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
  const char* end = text.data() + text.size();
  if (begin == end || (*begin == '-' && begin + 1 == end)) return NumberStatus::NotANumber;
  for (const char* p = (*begin == '-' ? begin + 1 : begin); p != end; ++p)
    if (*p < '0' || *p > '9') {
      const NumberStatus s = parseNumber(text, ignored);
      return s == NumberStatus::Ok ? NumberStatus::NotWhole : s;
    }
  long v = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end) return NumberStatus::NotWhole;
  out = v;
  return NumberStatus::Ok;
}

std::string numberProblem(NumberStatus status, std::string_view text) {
  // The text as given (long ones shortened), or only its length if it is not printable.
  const bool printable = invalidUtf8(text) == std::string_view::npos && text.find('\0') == std::string_view::npos;
  const std::string plain = !printable ? fmt::format("{} bytes that are not UTF-8 text", text.size()) : shortText(text, 80);
  const std::string quoted = printable ? fmt::format("'{}'", plain) : plain;
  switch (status) {
    case NumberStatus::Ok: return {};
    case NumberStatus::NotANumber: return text.empty() ? "expected a number, got nothing" : "expected a number, got " + quoted;
    case NumberStatus::NotFinite: return "expected a finite number, got " + plain;
    case NumberStatus::NotWhole: return "expected a whole number, got " + quoted;
  }
  return {};
}

}  // namespace cdcr::io
