#pragma once
// Discovers plugin libraries along a search path, checks them before trusting
// them, and creates stage instances by name.

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vsnet/plugin/plugin_api.h"

namespace vsnet {

/// A plugin that cannot be found, created or used for a stage; the message
/// names the plugin, the file and the reason, and lists the alternatives.
class VSNET_API PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~PluginError() override;
};

/// One accepted plugin library.
struct LoadedPlugin {
  std::string path;                  // the .so file
  const PluginInfo* info = nullptr;  // lives in the library
  std::shared_ptr<void> library;     // the dlopen handle; closes when the last holder goes
};

/// A stage object created by a plugin. Move-only. It keeps the plugin's
/// library loaded for as long as it lives and hands the object back to the
/// library's own destroy function, so the allocating library frees it.
template <class Stage>
class PluginInstance {
 public:
  PluginInstance() = default;
  PluginInstance(Stage* object, const LoadedPlugin& plugin)
      : library_(plugin.library), info_(plugin.info), object_(object) {}
  PluginInstance(PluginInstance&& other) noexcept { swap(other); }
  PluginInstance& operator=(PluginInstance&& other) noexcept {
    PluginInstance(std::move(other)).swap(*this);
    return *this;
  }
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;
  ~PluginInstance() { reset(); }

  void reset() {
    if (object_ != nullptr) info_->destroy(static_cast<void*>(object_));
    object_ = nullptr;
    info_ = nullptr;
    library_.reset();  // after destroy: the code of destroy lives in the library
  }

  Stage* get() const { return object_; }
  Stage* operator->() const { return object_; }
  Stage& operator*() const { return *object_; }
  explicit operator bool() const { return object_ != nullptr; }
  /// The plugin's info (name, version); valid while this instance lives.
  const PluginInfo& info() const { return *info_; }

 private:
  void swap(PluginInstance& other) noexcept {
    std::swap(library_, other.library_);
    std::swap(info_, other.info_);
    std::swap(object_, other.object_);
  }

  std::shared_ptr<void> library_;
  const PluginInfo* info_ = nullptr;
  Stage* object_ = nullptr;
};

class VSNET_API PluginRegistry {
 public:
  /// Loads every `libvsnet_*.so` in `search_dirs`, in order (files sorted by
  /// name within a directory). Refused libraries become diagnostics; nothing
  /// here throws for a bad plugin.
  explicit PluginRegistry(std::vector<std::string> search_dirs);
  PluginRegistry(PluginRegistry&&) noexcept;
  PluginRegistry& operator=(PluginRegistry&&) noexcept;
  ~PluginRegistry();

  /// The contract's search path: `extra_dirs` (--plugin-path, in order), then
  /// $VSNET_PLUGIN_PATH (colon-separated), then the installed plugin folder
  /// (<libdir>/vsnet/plugins beside the engine library) when it exists, else
  /// the build tree's plugin folder.
  static std::vector<std::string> default_search_path(const std::vector<std::string>& extra_dirs = {});

  const std::vector<std::string>& search_dirs() const { return search_dirs_; }
  const std::vector<LoadedPlugin>& plugins() const { return plugins_; }
  /// One line per refused library or unusable directory, e.g.
  /// "refused /p/libvsnet_planner_x.so: built for plugin API version 2, this engine implements version 1".
  const std::vector<std::string>& diagnostics() const { return diagnostics_; }

  /// nullptr when there is no such plugin.
  const LoadedPlugin* lookup(PluginKind kind, std::string_view name) const;
  /// Throws PluginError: an unknown name lists the available plugins of that
  /// kind; a plugin of another kind says so; a refused one repeats why.
  const LoadedPlugin& find_plugin(PluginKind kind, std::string_view name) const;
  const PluginInfo& find(PluginKind kind, std::string_view name) const {
    return *find_plugin(kind, name).info;
  }
  std::vector<const LoadedPlugin*> of_kind(PluginKind kind) const;

  /// find() + vsnet::make_params(): throws PluginError or ParamError.
  Params make_params(PluginKind kind, std::string_view name,
                     const std::vector<std::pair<std::string, std::string>>& raw = {}) const;

  /// Creates an instance. `params` must come from make_params() for this
  /// plugin; a default-constructed Params means all defaults. Throws
  /// PluginError (with the plugin's own message when its create() fails).
  template <class Stage>
  PluginInstance<Stage> create(std::string_view name, const Params& params = Params()) const {
    const LoadedPlugin& plugin = find_plugin(StageKind<Stage>::value, name);
    return PluginInstance<Stage>(static_cast<Stage*>(create_raw(plugin, params)), plugin);
  }
  PluginInstance<Planner> create_planner(std::string_view name, const Params& params = Params()) const {
    return create<Planner>(name, params);
  }
  PluginInstance<Trajectory> create_trajectory(std::string_view name,
                                               const Params& params = Params()) const {
    return create<Trajectory>(name, params);
  }
  PluginInstance<Guidance> create_guidance(std::string_view name, const Params& params = Params()) const {
    return create<Guidance>(name, params);
  }
  PluginInstance<Controller> create_controller(std::string_view name,
                                               const Params& params = Params()) const {
    return create<Controller>(name, params);
  }

 private:
  void load_directory(const std::string& dir);
  void load_file(const std::string& path);
  void* create_raw(const LoadedPlugin& plugin, const Params& params) const;

  std::vector<std::string> search_dirs_;
  std::vector<LoadedPlugin> plugins_;
  std::vector<std::string> diagnostics_;
  // (file, reason) of refused libraries that did declare a name, to explain a
  // later lookup of that name
  struct Refused {
    std::string name;
    std::string diagnostic;
  };
  std::vector<Refused> refused_;
  std::vector<std::string> seen_files_;  // canonical paths, to skip a directory given twice
};

/// `vsnet plugins --json`: {"schema": "vsnet.plugins/1", "api_version", "search_path",
/// "plugins": [{kind, name, version, description, file, needs_distance_field,
/// params: [{name, type, default, unit, min, max, choices, doc}]}], "diagnostics"}.
VSNET_API std::string to_json(const PluginRegistry& registry);
/// `vsnet plugins`: a human-readable listing, grouped by kind.
VSNET_API std::string to_text(const PluginRegistry& registry);

}  // namespace vsnet
