#include "cdcr/io/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "cdcr/model/limits.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr::io {
namespace {

// Closes a file descriptor on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

const char* kindOf(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string readInputFile(const std::string& path, const char* what) {
  if (path.empty()) throw InvalidParameter(fmt::format("{}: the file name is empty", what));
  requireText(path, fmt::format("{}: file name", what));
  const std::string shown = messagePath(path);  // the name as the messages below print it
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait for one. Whatever the
  // name points to is judged by fstat on the opened descriptor (no check-then-open race).
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (f.fd < 0 && errno == ENOENT) throw InvalidParameter(fmt::format("{}: cannot open {}", shown, what));
  if (f.fd < 0) throw InvalidParameter(fmt::format("{}: cannot open {}: {}", shown, what, std::strerror(errno)));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw InvalidParameter(fmt::format("{}: cannot open {}: {}", shown, what, std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw InvalidParameter(fmt::format("{}: cannot open {}: {}, not a regular file", shown, what, kindOf(st.st_mode)));
  const auto limit = limits::kInputFileBytes;
  if (static_cast<unsigned long long>(st.st_size) > limit)
    throw InvalidParameter(
        fmt::format("{}: {} of {} bytes, above the limit of {} bytes (docs/scenario-file.md, Limits)", shown, what, st.st_size, limit));
  // Read once, to the end or one byte past the limit (the file may grow while it is read).
  std::string text;
  text.resize(std::min<std::size_t>(static_cast<std::size_t>(st.st_size), limit) + 1);
  std::size_t got = 0;
  while (true) {
    if (got == text.size()) {
      if (text.size() > limit) break;
      text.resize(std::min(limit + 1, 2 * text.size()));
    }
    const ssize_t r = ::read(f.fd, text.data() + got, text.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw InvalidParameter(fmt::format("{}: cannot read {}: {}", shown, what, std::strerror(errno)));
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  if (got > limit)
    throw InvalidParameter(
        fmt::format("{}: {} of more than {} bytes, above the limit (docs/scenario-file.md, Limits)", shown, what, limit));
  text.resize(got);
  if (const std::size_t bad = invalidUtf8(text); bad != std::string_view::npos || text.find('\0') != std::string::npos) {
    const std::size_t at = std::min(bad, text.find('\0'));
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    throw InvalidParameter(fmt::format("{}:{}: {}: byte 0x{:02X} is not {} (a {} is UTF-8 text)", path, line, what,
                                       static_cast<unsigned char>(text[at]), text[at] == '\0' ? "text" : "valid UTF-8", what));
  }
  return text;
}

std::size_t invalidUtf8(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte (RFC 3629, table 3-7)
    if (c >= 0xC2 && c <= 0xDF)
      len = 2;
    else if (c == 0xE0)
      len = 3, lo = 0xA0;
    else if ((c >= 0xE1 && c <= 0xEC) || (c >= 0xEE && c <= 0xEF))
      len = 3;
    else if (c == 0xED)
      len = 3, hi = 0x9F;  // no surrogates
    else if (c == 0xF0)
      len = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3)
      len = 4;
    else if (c == 0xF4)
      len = 4, hi = 0x8F;  // not above U+10FFFF
    else
      return i;
    if (i + len > n) return i;
    if (p[i + 1] < lo || p[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (p[i + k] < 0x80 || p[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string_view::npos;
}

std::string shortText(std::string_view text, std::size_t max) {
  if (text.size() <= max) return std::string(text);
  std::size_t cut = max;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
  return fmt::format("{}... ({} bytes)", text.substr(0, cut), text.size());
}

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  while (!text.empty()) {
    const std::size_t bad = invalidUtf8(text);
    const std::string_view good = text.substr(0, bad);
    for (const char c : good) {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t' && c != '\n') || u == 0x7F)
        out += fmt::format("\\x{:02X}", u);
      else
        out += c;
    }
    if (bad == std::string_view::npos) break;
    out += fmt::format("\\x{:02X}", static_cast<unsigned char>(text[bad]));
    text.remove_prefix(bad + 1);
  }
  return out;
}

std::string quotedName(std::string_view name) {
  const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (plain) return std::string(name);
  std::string escaped;  // the name's own '"' and '\\' first, then the bytes that are not text
  for (const char c : shortText(name, 60)) {
    if (c == '"' || c == '\\') escaped += '\\';
    escaped += c;
  }
  return "\"" + printable(escaped) + "\"";
}

std::string messagePath(std::string_view path) {
  const bool control = std::any_of(path.begin(), path.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
  const bool plain = path.size() <= 200 && !control && path.find(": ") == std::string_view::npos &&
                     path.find_first_of("\"\\") == std::string_view::npos && printable(path) == path;
  return plain ? std::string(path) : quotedName(path);
}

void requireText(std::string_view text, const std::string& where) {
  const std::size_t bad = invalidUtf8(text);
  const std::size_t nul = text.find('\0');
  if (bad == std::string_view::npos && nul == std::string_view::npos) return;
  const std::size_t at = std::min(bad, nul);
  throw InvalidParameter(fmt::format("{}: byte 0x{:02X} at offset {} is not {}", where, static_cast<unsigned char>(text[at]), at,
                                     at == nul ? "text (NUL)" : "valid UTF-8"));
}

}  // namespace cdcr::io
