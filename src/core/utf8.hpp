#pragma once
// Private to posegeo_core: keeping error messages printable UTF-8 whatever bytes
// the input held (the CLI prints them, the Python module turns them into str).
#include <cstddef>
#include <string>
#include <string_view>

namespace posegeo::detail {

// Length of the valid UTF-8 sequence at t[i] (1–4), or 0 when the bytes there are
// not one (a stray continuation byte, an overlong form, a surrogate, past U+10FFFF).
std::size_t utf8_length(std::string_view t, std::size_t i);

// t with every control byte (but none of tab) and every byte that is not part of a
// valid UTF-8 sequence replaced by '?'.
std::string printable_utf8(std::string_view t);

}  // namespace posegeo::detail
