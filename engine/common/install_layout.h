#pragma once
// Where the engine's files are, found from the running code itself: the
// engine is linked statically into `vsnet`, the Python module and the tests,
// and dynamically into plugins' hosts, so the module holding the code may be
// <prefix>/bin/vsnet, <prefix>/lib/libvsnet_engine.so, <build>/vsnet or
// <build>/tests/test_x. Each lies at most a few folders below the prefix (or
// the build tree, which mirrors the installed layout), so the prefix is the
// nearest ancestor holding the wanted file. No source path is compiled in.

#include <dlfcn.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace vsnet {

/// The folder of the module (executable or shared library) holding `anchor`,
/// a function of the engine; empty when it cannot be told.
inline std::filesystem::path module_dir_of(const void* anchor) {
  Dl_info self{};
  if (dladdr(anchor, &self) == 0 || self.dli_fname == nullptr) return {};
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::absolute(self.dli_fname, ec);
  return ec ? std::filesystem::path() : file.parent_path();
}

/// `<ancestor>/<relative>` for the nearest ancestor of `start` (itself
/// included, at most `levels` up) where `<ancestor>/<relative>/<probe>`
/// exists; empty when none does.
inline std::filesystem::path find_in_ancestors(const std::filesystem::path& start,
                                               const std::filesystem::path& relative,
                                               const std::filesystem::path& probe, int levels = 4) {
  std::error_code ec;
  std::filesystem::path dir = start;
  for (int i = 0; i <= levels && !dir.empty(); ++i) {
    const std::filesystem::path candidate = dir / relative;
    if (std::filesystem::exists(candidate / probe, ec)) return candidate.lexically_normal();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return {};
}

}  // namespace vsnet
