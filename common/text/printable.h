#pragma once
// Text that arrives from outside (robot ids, feature classes) is checked at the door and
// escaped wherever it is shown, so a bad byte can neither break a JSON writer later (JSON
// strings must be UTF-8) nor forge a log line (a robot id with a newline).
//
// UTF-8 is well formed as the Unicode Standard's Table 3-7 defines it: no overlong forms,
// no surrogates (U+D800..U+DFFF), nothing above U+10FFFF, no truncated sequence. The
// control characters are Unicode's general category Cc: C0 (U+0000..U+001F), DEL (U+007F)
// and C1 (U+0080..U+009F).
#include <string>
#include <string_view>

namespace comap::text {

// True when every byte belongs to a well-formed UTF-8 sequence (the empty string is).
bool is_valid_utf8(std::string_view text);

// True when text is valid UTF-8 and holds no control character.
bool is_printable_utf8(std::string_view text);

// text as it may be shown on one line: printable characters as they are, a backslash as
// "\\", and every byte of a control character or of an ill-formed sequence as "\xNN"
// (upper-case hex), so the result is printable UTF-8 and tells the original bytes apart.
std::string escape_for_display(std::string_view text);

}  // namespace comap::text
