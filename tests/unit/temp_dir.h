#pragma once
// A fresh, empty folder for one test's files, under this build's tree: other
// checkouts on the same machine run the same tests at the same time, and a
// fixed /tmp path let one wipe or read another's files mid-test.
#include <filesystem>
#include <string>

namespace vsnet::test {

/// VSNET_BINARY_DIR/test_tmp/NAME, emptied; NAME must be unique among the tests.
inline std::filesystem::path temp_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(VSNET_BINARY_DIR) / "test_tmp" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vsnet::test
