#include "robots/abba/core/registry.hpp"

#include "robots/abba/core/builtin_nodes.hpp"
#include "robots/abba/core/errors.hpp"

namespace abba {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

class FunctionFd final : public FeatureDetector {
 public:
  explicit FunctionFd(Registry::FdFunction fn) : fn_(std::move(fn)) {}
  double update(const FdContext& ctx) override { return fn_(ctx); }

 private:
  Registry::FdFunction fn_;
};

class FunctionCm final : public CompetenceModule {
 public:
  FunctionCm(Registry::CmHook a, Registry::CmIterate i, Registry::CmHook d)
      : on_activate_(std::move(a)), on_iterate_(std::move(i)), on_deactivate_(std::move(d)) {}
  void activate(CmContext& ctx) override {
    if (on_activate_) on_activate_(ctx);
  }
  CmStatus iterate(CmContext& ctx) override { return on_iterate_ ? on_iterate_(ctx) : CmStatus::Running; }
  void deactivate(CmContext& ctx) override {
    if (on_deactivate_) on_deactivate_(ctx);
  }

 private:
  Registry::CmHook on_activate_;
  Registry::CmIterate on_iterate_;
  Registry::CmHook on_deactivate_;
};

}  // namespace

Registry Registry::with_builtins() {
  Registry r;
  r.register_fd("scripted", [](const FdSpec& spec, const BuildContext&) {
    return std::make_unique<ScriptedFd>(spec.init);
  });
  r.register_fd(
      "timer",
      [](const FdSpec& spec, const BuildContext&) {
        const double period = spec.params.get_double("period_s");
        if (!(period > 0.0)) throw ConfigError("period_s", "must be > 0");
        return std::make_unique<TimerFd>(period);
      },
      {"period_s"});
  r.register_cm("scripted", [](const CmSpec& spec, const BuildContext& ctx) {
    std::vector<std::pair<FdId, double>> effects;
    for (std::size_t i = 0; i < spec.effects.size(); ++i) {
      const auto& [name, value] = spec.effects[i];
      const FdId id = ctx.fd_id(name);
      if (id == kNone) throw ConfigError("effects." + name, "undefined FD '" + name + "'");
      if (!(value >= 0.0 && value <= 1.0)) {
        throw ConfigError("effects." + name, "confidence must be in [0,1]");
      }
      effects.emplace_back(id, value);
    }
    if (spec.duration < 1) throw ConfigError("duration", "must be an integer >= 1");
    const bool finish = spec.finish.value_or(!spec.effects.empty());
    return std::make_unique<ScriptedCm>(std::move(effects), spec.duration, finish);
  });
  return r;
}

void Registry::register_fd(const std::string& type, FdFactory factory, std::vector<std::string> keys) {
  fds_[type] = FdEntry{std::move(factory), std::move(keys)};
}

void Registry::register_cm(const std::string& type, CmFactory factory, std::vector<std::string> keys) {
  cms_[type] = CmEntry{std::move(factory), std::move(keys)};
}

void Registry::register_fd_function(const std::string& type, FdFunction fn) {
  register_fd(type, [fn = std::move(fn)](const FdSpec&, const BuildContext&) {
    return std::make_unique<FunctionFd>(fn);
  });
}

void Registry::register_cm_functions(const std::string& type, CmHook on_activate, CmIterate on_iterate,
                                     CmHook on_deactivate) {
  register_cm(type, [=](const CmSpec&, const BuildContext&) {
    return std::make_unique<FunctionCm>(on_activate, on_iterate, on_deactivate);
  });
}

std::vector<std::string> Registry::fd_types() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : fds_) out.push_back(k);
  return out;
}

std::vector<std::string> Registry::cm_types() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : cms_) out.push_back(k);
  return out;
}

const std::vector<std::string>& Registry::fd_keys(const std::string& type) const {
  auto it = fds_.find(type);
  if (it == fds_.end()) throw ConfigError("type", "unknown FD type '" + type + "' (known: " + join(fd_types()) + ")");
  return it->second.keys;
}

const std::vector<std::string>& Registry::cm_keys(const std::string& type) const {
  auto it = cms_.find(type);
  if (it == cms_.end()) throw ConfigError("type", "unknown CM type '" + type + "' (known: " + join(cm_types()) + ")");
  return it->second.keys;
}

std::unique_ptr<FeatureDetector> Registry::make_fd(const FdSpec& spec, const BuildContext& ctx) const {
  fd_keys(spec.type);  // throws for an unknown type
  return fds_.at(spec.type).factory(spec, ctx);
}

std::unique_ptr<CompetenceModule> Registry::make_cm(const CmSpec& spec, const BuildContext& ctx) const {
  cm_keys(spec.type);
  return cms_.at(spec.type).factory(spec, ctx);
}

}  // namespace abba
