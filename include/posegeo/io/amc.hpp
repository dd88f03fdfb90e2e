#pragma once
// Acclaim Motion Capture reader and writer (`.amc`, `.amc.gz`).
#include <string>
#include <string_view>

#include "posegeo/core/motion.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo {

// Reads every frame. fps is stored in the Motion (AMC carries none).
// Throws InputError("FILE:LINE: ...").
Motion read_amc(const std::string& path, const Skeleton& skeleton, double fps = 120.0);
Motion parse_amc(std::string_view text, const Skeleton& skeleton, const std::string& name,
                 double fps = 120.0);

// Writes an AMC (`:FULLY-SPECIFIED`, `:DEGREES`, frames numbered from 1) whole or
// not at all (temporary file, then rename). `.gz` paths are gzipped.
void write_amc(const std::string& path, const Motion& motion, const Skeleton& skeleton);
std::string format_amc(const Motion& motion, const Skeleton& skeleton);

}  // namespace posegeo
