#include "common/logging/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace mrslam {

std::optional<spdlog::level::level_enum> ParseLogLevel(const std::string& name) {
  if (name == "trace") return spdlog::level::trace;
  if (name == "debug") return spdlog::level::debug;
  if (name == "info") return spdlog::level::info;
  if (name == "warn" || name == "warning") return spdlog::level::warn;
  if (name == "error") return spdlog::level::err;
  if (name == "critical") return spdlog::level::critical;
  if (name == "off") return spdlog::level::off;
  return std::nullopt;
}

std::shared_ptr<spdlog::logger> CreateServiceLogger(const std::string& service,
                                                    spdlog::level::level_enum level) {
  spdlog::drop(service);
  auto logger = spdlog::stderr_color_mt(service);
  logger->set_level(level);
  // ISO-like UTC-free local time with milliseconds, level and the service name.
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e [%n] [%l] %v");
  spdlog::set_default_logger(logger);
  return logger;
}

RateLimitedLog::RateLimitedLog(std::shared_ptr<spdlog::logger> logger,
                               std::chrono::milliseconds interval, Clock clock)
    : logger_(std::move(logger)), interval_(interval), clock_(std::move(clock)) {}

bool RateLimitedLog::Warn(const std::string& key, const std::string& message) {
  Entry& e = entries_[key];
  ++e.total;
  const auto now = clock_();
  if (e.ever_logged && now - e.last_logged < interval_) {
    ++e.suppressed;
    return false;
  }
  if (e.suppressed > 0) {
    logger_->warn("{} ({} similar held back)", message, e.suppressed);
  } else {
    logger_->warn("{}", message);
  }
  e.suppressed = 0;
  e.last_logged = now;
  e.ever_logged = true;
  return true;
}

uint64_t RateLimitedLog::count(const std::string& key) const {
  auto it = entries_.find(key);
  return it == entries_.end() ? 0 : it->second.total;
}

}  // namespace mrslam
