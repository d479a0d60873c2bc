#pragma once
// Logging: spdlog to stderr and, when a log directory is given, to <dir>/<name>.log.
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace pal {

// Sets the default logger for this process. `level` is an spdlog level name.
std::shared_ptr<spdlog::logger> setup_logging(const std::string& name, const std::string& log_dir,
                                              const std::string& level);

}  // namespace pal
