#pragma once
// One-line messages for InputError: every folder (io, model_io, runtime, jmi, motion) reports
// bad input through these, so messages read alike and hostile text cannot break them over lines.
#include <cstddef>
#include <string>
#include <string_view>

#include "host/common/error.h"

namespace sigcl {

// `origin: what`, as an InputError. Every parser reports through this so messages read alike;
// the text goes through one_line, so a hostile file cannot break the message over lines.
[[noreturn]] void fail_input(const std::string& origin, const std::string& what);

// The longest error message sigcl prints for bad input; longer ones are cut with "...".
constexpr std::size_t kMaxMessageChars = 2000;

// `text` with control characters escaped (\n → "\x0a") and cut at `max_chars` bytes.
std::string one_line(std::string_view text, std::size_t max_chars = kMaxMessageChars);

// `"text"` with control characters escaped and long text cut, for quoting user data in a
// one-line message.
std::string quoted(std::string_view text, std::size_t max_chars = 40);

// A number for a message: up to 6 significant digits, no trailing zeros ("0.5", "3605", "nan").
std::string number_text(double v);

}  // namespace sigcl
