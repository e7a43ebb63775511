#pragma once
// The few Unicode conversions the file formats need: numpy stores strings as UTF-32, Praat may
// write UTF-16, everything inside sigcl is UTF-8.
#include <string>
#include <string_view>

namespace sigcl::io {

void append_utf8(std::string& out, char32_t code_point);  // invalid code points become U+FFFD
// Decodes UTF-8; malformed sequences become U+FFFD, so user text never aborts a parse here.
std::u32string decode_utf8(std::string_view text);
// A text file's bytes as UTF-8: a UTF-8 BOM is dropped, UTF-16 (LE or BE, by its BOM) converted.
std::string text_to_utf8(std::string_view bytes);

}  // namespace sigcl::io
