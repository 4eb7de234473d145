// Reading input files and checking text: the one way every loader (robot, scenario,
// comparison, tuning and tracking files, CSV inputs) reads a file, and the one check of
// text that comes from outside (files, --set values, names).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace cdcr::io {

/// The whole content of an input file, read once. The file must be a regular file (a FIFO,
/// a device, a socket or a folder is refused without being opened for reading, so a reader
/// never blocks), at most limits::kInputFileBytes long, and valid UTF-8 text. `what` names it
/// in the messages ("robot file"). Throws InvalidParameter "<path>: <what>: ...".
std::string readInputFile(const std::string& path, const char* what);

/// The offset of the first byte of `text` that is not part of well-formed UTF-8 (overlong
/// forms, surrogates and code points above U+10FFFF included), or std::string_view::npos.
std::size_t invalidUtf8(std::string_view text);

/// `text` for a message: as it is up to `max` bytes, else its first `max` bytes cut at a
/// character boundary and "... (N bytes)" (so that a message stays valid UTF-8 and short).
std::string shortText(std::string_view text, std::size_t max = 60);

/// `text` safe to print and to put in a message (which Python turns into a str): every byte
/// that is not part of well-formed UTF-8, NUL and every other control character except tab
/// and newline written as "\xNN"; well-formed text comes back unchanged.
std::string printable(std::string_view text);

/// A name from the input (a YAML key, a CSV column) for a message: as it is when it is a plain
/// name (letters, digits, '_' and '-'), else in double quotes (a '"' or '\' in it escaped by a
/// '\'), printable() and shortened, so that no name can read as part of the message (a key
/// "a: b" or "x.yaml:3: ").
std::string quotedName(std::string_view name);

/// A file name from the input for a message: as it is unless it could read as part of the
/// message (it holds ": ", a quote, a backslash, a control character or a byte that is not
/// UTF-8, or is longer than 200 bytes), then as quotedName() gives it.
std::string messagePath(std::string_view path);

/// Throws InvalidParameter "<where>: <why>" if `text` is not valid UTF-8 or holds a NUL
/// character; `where` locates it (e.g. "robot.yaml:3: name"), the message quotes the
/// offending byte by its hexadecimal value.
void requireText(std::string_view text, const std::string& where);

}  // namespace cdcr::io
