#pragma once
// Node types by name, so that networks are declared in YAML and robots register their own
// types (the BehaviorTree.CPP factory idea). Each type lists the extra keys it accepts;
// the loader rejects others.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "robots/abba/core/nodes.hpp"
#include "robots/abba/core/spec.hpp"

namespace abba {

// Lets a factory resolve the FD names a spec mentions (a scripted CM's effects).
class BuildContext {
 public:
  virtual ~BuildContext() = default;
  virtual FdId fd_id(const std::string& name) const = 0;  // kNone when undefined
};

class Registry {
 public:
  using FdFactory = std::function<std::unique_ptr<FeatureDetector>(const FdSpec&, const BuildContext&)>;
  using CmFactory = std::function<std::unique_ptr<CompetenceModule>(const CmSpec&, const BuildContext&)>;

  // The types every network has: FD "scripted" and "timer", CM "scripted".
  static Registry with_builtins();

  void register_fd(const std::string& type, FdFactory factory, std::vector<std::string> keys = {});
  void register_cm(const std::string& type, CmFactory factory, std::vector<std::string> keys = {});

  // Lambda helpers: a trivial FD is a function of the clock; a trivial CM is three
  // functions (any may be empty; an empty iterate keeps running).
  using FdFunction = std::function<double(const FdContext&)>;
  void register_fd_function(const std::string& type, FdFunction fn);
  using CmHook = std::function<void(CmContext&)>;
  using CmIterate = std::function<CmStatus(CmContext&)>;
  void register_cm_functions(const std::string& type, CmHook on_activate, CmIterate on_iterate,
                             CmHook on_deactivate);

  bool has_fd(const std::string& type) const { return fds_.count(type) != 0; }
  bool has_cm(const std::string& type) const { return cms_.count(type) != 0; }
  std::vector<std::string> fd_types() const;
  std::vector<std::string> cm_types() const;
  // Extra keys the type accepts (beyond the schema's own); throws if unknown.
  const std::vector<std::string>& fd_keys(const std::string& type) const;
  const std::vector<std::string>& cm_keys(const std::string& type) const;

  // Throws ConfigError("type", ...) listing the known types when the type is unknown.
  std::unique_ptr<FeatureDetector> make_fd(const FdSpec& spec, const BuildContext& ctx) const;
  std::unique_ptr<CompetenceModule> make_cm(const CmSpec& spec, const BuildContext& ctx) const;

 private:
  struct FdEntry {
    FdFactory factory;
    std::vector<std::string> keys;
  };
  struct CmEntry {
    CmFactory factory;
    std::vector<std::string> keys;
  };
  std::map<std::string, FdEntry> fds_;
  std::map<std::string, CmEntry> cms_;
};

}  // namespace abba
