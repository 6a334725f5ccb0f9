// What a plugin built against plugin API 4 exports, byte for byte at the
// front: its PluginInfo starts with api_version = 4 (every version keeps that
// field first, so that the loader can refuse a plugin before trusting
// anything else of it). Built without vsnet's headers on purpose: a binary
// from an older SDK is all the engine sees.
#include <cstddef>
#include <cstdint>

namespace {

struct PluginInfoApi4Prefix {
  int api_version = 4;
  std::size_t info_size = 0;
  std::uint64_t layout_hash = 0;
};

const PluginInfoApi4Prefix kInfo{};

}  // namespace

extern "C" __attribute__((visibility("default"))) const void* vsnet_plugin_info() { return &kInfo; }
