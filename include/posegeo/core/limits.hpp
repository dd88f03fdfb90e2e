#pragma once
// The limits posegeo puts on what an input may cost, in one place (docs/limits.md):
// the range of every number read from an option or a file header, the memory that
// parsed frames, matrices and geodesic solves may take, and frame rates.
#include <cstddef>
#include <string>
#include <string_view>

namespace posegeo {

// ---- numbers ------------------------------------------------------------------
// The one range check of numeric options and header values: returns v when it is
// finite and lo <= v <= hi, else throws UsageError "NAME VALUE: must be between LO
// and HI" (plus `why`, when given).
double check_range(std::string_view name, double v, double lo, double hi, std::string_view why = {});
// The same as a message: "" when v is in range (for readers, which throw InputError).
std::string range_problem(std::string_view name, double v, double lo, double hi);
// A number the way messages show it: shortest round trip ("1e+308", "0.04").
std::string number_text(double v);

// Frame rates (Hz) posegeo accepts anywhere: --source-fps, --fps, a BVH Frame Time
// (as 1/t), and the rate of a motion it writes, so what posegeo writes it reads back.
inline constexpr double kMinFrameRate = 1e-3;  // one frame per 1000 s
inline constexpr double kMaxFrameRate = 1e6;   // one frame per microsecond

// ---- memory -------------------------------------------------------------------
// What parsed frames, distance matrices and geodesic solves may take, in bytes:
// set_memory_limit(), else $POSEGEO_MAX_MEMORY, else 3/4 of the memory available
// when first asked (MemAvailable, within RLIMIT_AS and the cgroup's memory.max).
std::size_t memory_limit();
// 0 = back to the default. The CLI's --max-memory.
void set_memory_limit(std::size_t bytes);
// "8G", "512M", "64k", "1e9" (bytes; K/M/G/T are powers of 1024). UsageError otherwise.
std::size_t parse_size(std::string_view text, std::string_view name = "--max-memory");
// "3.8 GiB", "512 MiB".
std::string size_text(double bytes);
// Throws InputError(file, line, "<what> needs X, more than posegeo's memory limit of Y
// (raise it with --max-memory SIZE or POSEGEO_MAX_MEMORY)") when bytes > memory_limit();
// `advice` (how to ask for less, e.g. "or keep fewer frames with --stride K") follows it.
void check_memory(double bytes, const std::string& what, const std::string& file, long line = 0,
                  const std::string& advice = {});

}  // namespace posegeo
