#pragma once
// Acclaim Skeleton File reader (CMU). Plain or gzipped; CRLF; comments.
#include <string>
#include <string_view>

#include "posegeo/core/skeleton.hpp"

namespace posegeo {

// Reads and finalize()s a skeleton. Throws InputError("FILE:LINE: ...").
Skeleton read_asf(const std::string& path);
// Parses ASF text already in memory; `name` is used in messages.
Skeleton parse_asf(std::string_view text, const std::string& name);

}  // namespace posegeo
