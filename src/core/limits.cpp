#include "posegeo/core/limits.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "posegeo/core/error.hpp"

namespace posegeo {

std::string number_text(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

std::string range_problem(std::string_view name, double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return {};
  return std::string(name) + " " + number_text(v) + ": must be between " + number_text(lo) + " and " + number_text(hi);
}

double check_range(std::string_view name, double v, double lo, double hi, std::string_view why) {
  std::string problem = range_problem(name, v, lo, hi);
  if (problem.empty()) return v;
  if (!why.empty()) problem += " (" + std::string(why) + ")";
  throw UsageError(problem);
}

namespace {

std::atomic<std::size_t> g_limit{0};

std::size_t meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::size_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  const long pages = ::sysconf(_SC_AVPHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) : std::size_t{8} << 30;
}

std::size_t default_limit() {
  std::size_t avail = meminfo_available();
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) avail = std::min<std::size_t>(avail, rl.rlim_cur);
  std::ifstream cg("/sys/fs/cgroup/memory.max");
  std::string v;
  if (cg >> v && v != "max") {
    std::size_t b = 0;
    auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), b);
    if (ec == std::errc() && b > 0) avail = std::min(avail, b);
  }
  return std::max<std::size_t>(avail / 4 * 3, std::size_t{64} << 20);
}

}  // namespace

std::size_t parse_size(std::string_view text, std::string_view name) {
  // A decimal number (never hex, inf or nan: from_chars' general format), then an
  // optional unit; without one it counts bytes and must be whole ("1.9" is no size).
  double v = 0;
  const char* const b = text.data();
  const char* const e = b + text.size();
  const auto [end, ec] = std::from_chars(b, e, v, std::chars_format::general);
  std::string_view rest(end, static_cast<std::size_t>(e - end));
  double scale = ec == std::errc() && end != b ? 1 : 0;
  if (!rest.empty() && (rest.back() == 'B' || rest.back() == 'b')) rest.remove_suffix(1);
  if (rest.size() == 1) {
    switch (rest[0]) {
      case 'k': case 'K': scale *= 1024.0; break;
      case 'm': case 'M': scale *= 1024.0 * 1024; break;
      case 'g': case 'G': scale *= 1024.0 * 1024 * 1024; break;
      case 't': case 'T': scale *= 1024.0 * 1024 * 1024 * 1024; break;
      default: scale = 0;
    }
  } else if (!rest.empty() || v != std::floor(v)) {
    scale = 0;
  }
  const double bytes = v * scale;
  if (scale == 0 || !std::isfinite(bytes) || bytes < 1 || bytes > 1.0e18)
    throw UsageError(std::string(name) + " '" + std::string(text.substr(0, 40)) +
                     "': expected a size: a whole number of bytes (1500000, 1e9) or a number with K, M, G or T "
                     "(512M, 1.5G), at least 1 byte and at most 1e18");
  return static_cast<std::size_t>(bytes);
}

void set_memory_limit(std::size_t bytes) { g_limit.store(bytes); }

std::size_t memory_limit() {
  if (const std::size_t set = g_limit.load()) return set;
  static const std::size_t from_env_or_default = [] {
    if (const char* env = std::getenv("POSEGEO_MAX_MEMORY"); env && *env) return parse_size(env, "POSEGEO_MAX_MEMORY");
    return default_limit();
  }();
  return from_env_or_default;
}

std::string size_text(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return buf;
}

void check_memory(double bytes, const std::string& what, const std::string& file, long line,
                  const std::string& advice) {
  const std::size_t limit = memory_limit();
  if (!(bytes > static_cast<double>(limit))) return;
  throw InputError(file, line, what + " needs " + size_text(bytes) + ", more than posegeo's memory limit of " +
                                   size_text(static_cast<double>(limit)) +
                                   " (3/4 of the available memory by default; raise it with --max-memory SIZE "
                                   "or POSEGEO_MAX_MEMORY=SIZE, e.g. 64G)" +
                                   (advice.empty() ? "" : " " + advice));
}

}  // namespace posegeo
