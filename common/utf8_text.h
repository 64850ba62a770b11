#pragma once
// Text from input files (CAD face names, tolerance names, scan column names, file names) made
// valid UTF-8 for a format that allows nothing else (XML; JSON goes through json_text.h).

#include <string>
#include <string_view>

namespace cadinspect {

// text with every byte that does not start a well-formed UTF-8 sequence (RFC 3629: no overlong
// forms, no surrogates, nothing beyond U+10FFFF) written as U+FFFD; *replaced set to true when
// one was (left alone otherwise).
std::string ValidUtf8(std::string_view text, bool* replaced = nullptr);

}  // namespace cadinspect
