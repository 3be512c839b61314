#include "mc/runtime/log.hpp"

#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace mc::rt {
namespace {

const char* level_name(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "DEBUG";
    case LogLevel::kInfo: return "INFO ";
    case LogLevel::kWarn: return "WARN ";
    case LogLevel::kError: return "ERROR";
  }
  return "?";
}

bool debug_enabled() {
  static const bool enabled = [] {
    const char* v = std::getenv("MC_DEBUG");
    return v != nullptr && *v != '\0' && *v != '0';
  }();
  return enabled;
}

}  // namespace

void Logger::log(LogLevel level, const std::string& text) const {
  if (level == LogLevel::kDebug && !debug_enabled()) return;
  // The wall clock's local time to the millisecond: when it was said, not the messages' time.
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  tm local{};
  localtime_r(&now.tv_sec, &local);
  char stamp[32];
  const size_t n = std::strftime(stamp, sizeof stamp, "%H:%M:%S", &local);
  std::snprintf(stamp + n, sizeof stamp - n, ".%03ld", now.tv_nsec / 1000000);
  // One fprintf per line keeps lines of concurrent services whole in a shared log.
  std::fprintf(stderr, "%s [%s] %s %s\n", stamp, name_.c_str(), level_name(level), text.c_str());
}

}  // namespace mc::rt
