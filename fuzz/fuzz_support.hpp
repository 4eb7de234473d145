// Shared by the libFuzzer targets: a private copy of the examples (so that files named
// inside an input, such as ../robots/dcm_cdcr.yaml, resolve), writing an input where the
// loaders expect a file, and the properties every loader must keep on any input.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cdcr/io/input_file.hpp"

namespace cdcr::fuzz {

namespace fs = std::filesystem;

/// A folder with copies of examples/paper, examples/robots, examples/calibration and
/// examples/campaigns, made
/// once per process and removed at exit.
inline const fs::path& workDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("cdcr_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    for (const char* sub : {"paper", "robots", "calibration", "campaigns"})
      fs::copy(fs::path(CDCR_SOURCE_DIR) / "examples" / sub, d / sub, fs::copy_options::recursive);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("cdcr_fuzz_" + std::to_string(::getpid())), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes the input as `name` inside workDir()/<folder> and returns its path.
inline std::string writeInput(const uint8_t* data, size_t size, const char* name, const char* folder = "paper") {
  const fs::path p = workDir() / folder / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

/// The properties of a rejection: a message that names something and is valid UTF-8 text
/// (it is printed, and the Python module turns it into a str). Anything else is a finding.
inline void checkMessage(const std::exception& e) {
  const std::string_view what = e.what();
  if (what.empty() || cdcr::io::invalidUtf8(what) != std::string_view::npos || what.find('\0') != std::string_view::npos) __builtin_trap();
  // A name quoted from the input (io::quotedName: "...", with \" and \\ escaped) or a value
  // quoted as '...' (after a space, up to the quote before a space, ',', ':', ')' or the end)
  // is the input's own text, which may spell anything, a location too: blanked before
  // counting the message's own locations.
  std::string blanked(what);
  for (std::size_t i = 0; i < blanked.size(); ++i) {
    if (blanked[i] == '"') {
      std::size_t j = i + 1;
      while (j < blanked.size() && blanked[j] != '"') j += blanked[j] == '\\' ? 2 : 1;
      if (j >= blanked.size()) break;
      for (std::size_t k = i + 1; k < j; ++k) blanked[k] = '_';
      i = j;
    } else if (blanked[i] == '\'' && (i == 0 || blanked[i - 1] == ' ' || blanked[i - 1] == '(')) {
      std::size_t j = blanked.size();
      for (std::size_t k = blanked.size(); k-- > i + 1;)  // the last quote that can close it
        if (blanked[k] == '\'' && (k + 1 == blanked.size() || std::string_view(" ,:)").find(blanked[k + 1]) != std::string_view::npos)) {
          j = k;
          break;
        }
      if (j == blanked.size()) continue;
      for (std::size_t k = i + 1; k < j; ++k) blanked[k] = '_';
      i = j;
    }
  }
  const std::string_view m = blanked;
  // No location twice: "<file>:<line>: " occurs at most once for each file and line.
  for (std::size_t colon = m.find(": "); colon != std::string_view::npos; colon = m.find(": ", colon + 2)) {
    std::size_t start = m.rfind(' ', colon);
    start = start == std::string_view::npos ? 0 : start + 1;
    const std::string_view token = m.substr(start, colon + 2 - start);  // e.g. "s.yaml:3: "
    const std::size_t c = token.find(':');
    // a line number of at least one digit: "x:: " is not a location
    if (c == std::string_view::npos || c + 4 > token.size() || token.find_first_not_of("0123456789", c + 1) != token.size() - 2) continue;
    if (m.find(token, colon + 2) != std::string_view::npos) __builtin_trap();
  }
}

/// Runs a loader on one input: accepted, or rejected with std::invalid_argument (every
/// loader's only way to say no). Other exceptions propagate and end the fuzzer as findings.
template <class F>
void expectLoadOrReject(F&& load) {
  try {
    load();
  } catch (const std::invalid_argument& e) {
    checkMessage(e);
  }
}

}  // namespace cdcr::fuzz
