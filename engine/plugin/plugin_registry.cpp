// The plugin loader: dlopen, check, keep alive, create by name.
#include "vsnet/plugin/plugin_registry.h"

#include "vsnet/common/install_layout.h"

#include <dlfcn.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "vsnet/plugin/json_escape.h"

namespace vsnet {

namespace fs = std::filesystem;

PluginError::~PluginError() = default;

namespace {

// Any function of the engine library: dladdr on it finds the library's file.
void engine_anchor() {}

bool valid_name(const char* name) {
  if (name == nullptr || *name == '\0') return false;
  for (const char* c = name; *c; ++c) {
    if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_')) return false;
  }
  return true;
}

bool valid_kind(PluginKind kind) {
  for (PluginKind k : kAllPluginKinds) {
    if (k == kind) return true;
  }
  return false;
}

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

}  // namespace

PluginRegistry::PluginRegistry(std::vector<std::string> search_dirs)
    : search_dirs_(std::move(search_dirs)) {
  for (const std::string& dir : search_dirs_) load_directory(dir);
}

PluginRegistry::PluginRegistry(PluginRegistry&&) noexcept = default;
PluginRegistry& PluginRegistry::operator=(PluginRegistry&&) noexcept = default;
PluginRegistry::~PluginRegistry() = default;

std::vector<std::string> PluginRegistry::default_search_path(
    const std::vector<std::string>& extra_dirs) {
  std::vector<std::string> dirs = extra_dirs;
  if (const char* env = std::getenv("VSNET_PLUGIN_PATH")) {
    std::string_view rest(env);
    while (!rest.empty()) {
      auto colon = rest.find(':');
      std::string_view dir = rest.substr(0, colon);
      if (!dir.empty()) dirs.emplace_back(dir);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  // An installed engine finds its plugins under its prefix; a build-tree
  // engine has no such folder and uses the build's plugin folder instead.
  // Never both, or every plugin would be refused once as a duplicate.
  std::error_code ec;
  const fs::path installed = find_in_ancestors(module_dir_of(reinterpret_cast<void*>(&engine_anchor)),
                                               VSNET_PLUGINS_FROM_PREFIX, ".", 3);
  if (!installed.empty() && fs::is_directory(installed, ec)) {
    dirs.push_back(installed.string());
    return dirs;
  }
#ifdef VSNET_PLUGIN_BUILD_DIR
  if (fs::is_directory(VSNET_PLUGIN_BUILD_DIR, ec)) dirs.emplace_back(VSNET_PLUGIN_BUILD_DIR);
#endif
  return dirs;
}

void PluginRegistry::load_directory(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    diagnostics_.push_back("plugin directory " + dir + " does not exist");
    return;
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string file = entry.path().filename().string();
    if (file.rfind("libvsnet_", 0) == 0 && file.size() > 3 &&
        file.compare(file.size() - 3, 3, ".so") == 0) {
      files.push_back(entry.path().string());
    }
  }
  if (ec) diagnostics_.push_back("cannot list plugin directory " + dir + ": " + ec.message());
  // sorted: which of two duplicates wins must not depend on the file system
  std::sort(files.begin(), files.end());
  for (const std::string& file : files) load_file(file);
}

void PluginRegistry::load_file(const std::string& path) {
  std::error_code ec;
  const std::string canonical = fs::weakly_canonical(path, ec).string();
  if (std::find(seen_files_.begin(), seen_files_.end(), canonical) != seen_files_.end()) return;
  seen_files_.push_back(canonical);

  auto refuse = [&](const std::string& reason, const char* name = nullptr) {
    diagnostics_.push_back("refused " + path + ": " + reason);
    if (name != nullptr) refused_.push_back({name, diagnostics_.back()});
  };

  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* error = dlerror();
    refuse(std::string("cannot load: ") + (error ? error : "unknown dlopen error"));
    return;
  }
  std::shared_ptr<void> library(handle, [](void* h) { dlclose(h); });

  dlerror();
  void* symbol = dlsym(handle, VSNET_PLUGIN_ENTRY_POINT);
  if (symbol == nullptr) {
    refuse("missing entry point " VSNET_PLUGIN_ENTRY_POINT
           "() (a plugin defines it with VSNET_PLUGIN(info))");
    return;
  }
  using EntryPoint = const PluginInfo* (*)();
  const PluginInfo* info = reinterpret_cast<EntryPoint>(symbol)();
  if (info == nullptr) {
    refuse(VSNET_PLUGIN_ENTRY_POINT "() returned null");
    return;
  }
  // the version comes first: with another version nothing else can be trusted
  if (info->api_version != kPluginApiVersion) {
    refuse("built for plugin API version " + std::to_string(info->api_version) +
           ", this engine implements version " + std::to_string(kPluginApiVersion) +
           "; rebuild the plugin against this engine");
    return;
  }
  if (info->info_size != sizeof(PluginInfo)) {
    refuse("PluginInfo has size " + std::to_string(info->info_size) + " bytes in the plugin, " +
           std::to_string(sizeof(PluginInfo)) +
           " in this engine (same API version, different headers); rebuild the plugin");
    return;
  }
  if (info->layout_hash != plugin_layout_hash()) {
    refuse("data layout differs from this engine's (other Eigen alignment or compiler flags?); "
           "rebuild the plugin with the engine's settings");
    return;
  }
  if (!valid_kind(info->kind)) {
    refuse("unknown plugin kind " + std::to_string(static_cast<int>(info->kind)));
    return;
  }
  if (!valid_name(info->name)) {
    refuse(std::string("invalid plugin name \"") + (info->name ? info->name : "(null)") +
           "\" (expected [a-z0-9_]+)");
    return;
  }
  const std::string label = std::string(to_string(info->kind)) + " '" + info->name + "'";
  if (info->create == nullptr || info->destroy == nullptr) {
    refuse(label + " has no create or destroy function", info->name);
    return;
  }
  if (info->param_count > 0 && info->params == nullptr) {
    refuse(label + " declares " + std::to_string(info->param_count) + " parameters but no array",
           info->name);
    return;
  }
  for (std::size_t i = 0; i < info->param_count; ++i) {
    const char* name = info->params[i].name;
    if (!valid_name(name)) {
      refuse(label + ": invalid parameter name \"" + (name ? name : "(null)") + "\"", info->name);
      return;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (std::string_view(name) == info->params[j].name) {
        refuse(label + ": parameter " + name + " declared twice", info->name);
        return;
      }
    }
  }
  try {
    vsnet::make_params(*info);  // every default must pass its own schema
  } catch (const ParamError& e) {
    refuse(label + ": parameter " + e.what(), info->name);
    return;
  }
  if (const LoadedPlugin* winner = lookup(info->kind, info->name)) {
    refuse("duplicate " + label + "; the one in " + winner->path +
           " comes first on the search path and is used");
    return;
  }
  plugins_.push_back({path, info, std::move(library)});
}

const LoadedPlugin* PluginRegistry::lookup(PluginKind kind, std::string_view name) const {
  for (const LoadedPlugin& plugin : plugins_) {
    if (plugin.info->kind == kind && name == plugin.info->name) return &plugin;
  }
  return nullptr;
}

std::vector<const LoadedPlugin*> PluginRegistry::of_kind(PluginKind kind) const {
  std::vector<const LoadedPlugin*> out;
  for (const LoadedPlugin& plugin : plugins_) {
    if (plugin.info->kind == kind) out.push_back(&plugin);
  }
  return out;
}

const LoadedPlugin& PluginRegistry::find_plugin(PluginKind kind, std::string_view name) const {
  if (const LoadedPlugin* plugin = lookup(kind, name)) return *plugin;
  const std::string wanted = std::string(to_string(kind)) + " plugin '" + std::string(name) + "'";
  std::vector<std::string> available;
  for (const LoadedPlugin* plugin : of_kind(kind)) available.emplace_back(plugin->info->name);
  const std::string alternatives =
      available.empty() ? std::string("no ") + to_string(kind) + " plugins are available"
                        : std::string("available ") + to_string(kind) + " plugins: " +
                              join(available, ", ");
  // the same name under another kind: the scenario put it in the wrong stage
  for (const LoadedPlugin& plugin : plugins_) {
    if (name == plugin.info->name) {
      throw PluginError(wanted + ": '" + std::string(name) + "' (" + plugin.path + ") is a " +
                        to_string(plugin.info->kind) + " plugin, not a " + to_string(kind) +
                        " plugin; " + alternatives);
    }
  }
  for (const Refused& refused : refused_) {
    if (refused.name == name) {
      throw PluginError(wanted + " was " + refused.diagnostic + "; " + alternatives);
    }
  }
  throw PluginError("unknown " + wanted + " (searched " +
                    (search_dirs_.empty() ? std::string("no directories") : join(search_dirs_, ":")) +
                    "); " + alternatives);
}

Params PluginRegistry::make_params(PluginKind kind, std::string_view name,
                                   const std::vector<std::pair<std::string, std::string>>& raw) const {
  return vsnet::make_params(find(kind, name), raw);
}

void* PluginRegistry::create_raw(const LoadedPlugin& plugin, const Params& params) const {
  const PluginInfo& info = *plugin.info;
  const std::string label = std::string(to_string(info.kind)) + " plugin '" + info.name + "'";
  Params defaults;
  const Params* given = &params;
  if (params.empty()) {
    defaults = vsnet::make_params(info);
    given = &defaults;
  } else if (params.kind() != info.kind || params.plugin() != info.name) {
    throw PluginError(label + ": parameters were validated for " + to_string(params.kind()) +
                      " plugin '" + params.plugin() + "'");
  }
  char error[1024] = "";
  void* object = info.create(given, error, sizeof(error));
  if (object == nullptr) {
    throw PluginError(label + " (" + plugin.path + ") failed to create an instance: " +
                      (error[0] ? error : "no reason given"));
  }
  return object;
}

// ---------------------------------------------------------------------------
// Listings

namespace {

std::string json_string(std::string_view s) { return "\"" + json_escape(s) + "\""; }

// shortest text that reads back exactly: 0.05, not 0.050000000000000003
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

std::string json_default(const Params::Value& value) {
  switch (value.type) {
    case ParamType::Number: return json_number(value.number);
    case ParamType::Integer: return std::to_string(value.integer);
    case ParamType::Bool: return value.boolean ? "true" : "false";
    case ParamType::String: return json_string(value.string);
    case ParamType::Vector: {
      std::string out = "[";
      for (std::size_t i = 0; i < value.vector.size(); ++i) {
        out += (i ? ", " : "") + json_number(value.vector[i]);
      }
      return out + "]";
    }
  }
  return "null";
}

std::string bound_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return json_number(v);
}

}  // namespace

std::string to_json(const PluginRegistry& registry) {
  std::string out = "{\n  \"schema\": \"vsnet.plugins/1\",\n  \"api_version\": " +
                    std::to_string(kPluginApiVersion) + ",\n  \"search_path\": [";
  for (std::size_t i = 0; i < registry.search_dirs().size(); ++i) {
    out += (i ? ", " : "") + json_string(registry.search_dirs()[i]);
  }
  out += "],\n  \"plugins\": [";
  bool first = true;
  for (PluginKind kind : kAllPluginKinds) {
    for (const LoadedPlugin* plugin : registry.of_kind(kind)) {
      const PluginInfo& info = *plugin->info;
      const Params defaults = make_params(info);
      out += first ? "\n" : ",\n";
      first = false;
      out += "    {\"kind\": " + json_string(to_string(info.kind)) +
             ", \"name\": " + json_string(info.name) +
             ", \"version\": " + json_string(info.version ? info.version : "") +
             ",\n     \"description\": " + json_string(info.description ? info.description : "") +
             ",\n     \"file\": " + json_string(plugin->path) +
             ", \"needs_distance_field\": " + (info.needs_distance_field ? "true" : "false") +
             ",\n     \"params\": [";
      for (std::size_t p = 0; p < info.param_count; ++p) {
        const ParamSpec& spec = info.params[p];
        out += p ? ",\n       " : "\n       ";
        out += "{\"name\": " + json_string(spec.name) + ", \"type\": " +
               json_string(to_string(spec.type)) + ", \"default\": " +
               json_default(defaults.values()[p]) + ", \"unit\": " +
               json_string(spec.unit ? spec.unit : "") + ", \"min\": " + json_number(spec.min) +
               ", \"max\": " + json_number(spec.max);
        if (spec.type == ParamType::Vector && spec.size) {
          out += ", \"size\": " + std::to_string(spec.size);
        }
        out += ", \"choices\": ";
        if (spec.choices == nullptr) {
          out += "null";
        } else {
          out += "[";
          std::string_view rest(spec.choices);
          bool first_choice = true;
          while (true) {
            auto bar = rest.find('|');
            out += (first_choice ? "" : ", ") + json_string(rest.substr(0, bar));
            first_choice = false;
            if (bar == std::string_view::npos) break;
            rest.remove_prefix(bar + 1);
          }
          out += "]";
        }
        out += ", \"doc\": " + json_string(spec.doc ? spec.doc : "") + "}";
      }
      out += info.param_count ? "\n     ]}" : "]}";
    }
  }
  out += first ? "],\n" : "\n  ],\n";
  out += "  \"diagnostics\": [";
  for (std::size_t i = 0; i < registry.diagnostics().size(); ++i) {
    out += (i ? ",\n    " : "\n    ") + json_string(registry.diagnostics()[i]);
  }
  out += registry.diagnostics().empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

std::string to_text(const PluginRegistry& registry) {
  std::ostringstream out;
  for (PluginKind kind : kAllPluginKinds) {
    const auto plugins = registry.of_kind(kind);
    out << to_string(kind) << " plugins:" << (plugins.empty() ? " (none)" : "") << "\n";
    for (const LoadedPlugin* plugin : plugins) {
      const PluginInfo& info = *plugin->info;
      const Params defaults = make_params(info);
      out << "  " << info.name << " " << (info.version ? info.version : "") << " - "
          << (info.description ? info.description : "")
          << (info.needs_distance_field ? " [needs a distance field]" : "") << "\n"
          << "    " << plugin->path << "\n";
      for (std::size_t p = 0; p < info.param_count; ++p) {
        const ParamSpec& spec = info.params[p];
        out << "    " << spec.name << " (" << to_string(spec.type) << ") = "
            << defaults.values()[p].text;
        if (spec.unit && *spec.unit) out << " " << spec.unit;
        if (!std::isinf(spec.min) || !std::isinf(spec.max)) {
          out << ", in [" << bound_text(spec.min) << ", " << bound_text(spec.max) << "]";
        }
        if (spec.choices) out << ", one of " << spec.choices;
        if (spec.type == ParamType::Vector && spec.size) out << ", " << spec.size << " numbers";
        if (spec.doc && *spec.doc) out << ": " << spec.doc;
        out << "\n";
      }
    }
  }
  if (!registry.diagnostics().empty()) {
    out << "diagnostics:\n";
    for (const std::string& line : registry.diagnostics()) out << "  " << line << "\n";
  }
  return out.str();
}

}  // namespace vsnet
