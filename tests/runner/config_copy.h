// A scratch copy of the shipped method configs, for tests that add a method of their own.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace vigo::test {

// Copies configs/ into the test's temporary directory under `name` (overwriting an earlier
// copy) and returns the directory.
inline std::string copyOfShippedConfigs(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::create_directories(dir);
  std::filesystem::copy(
      std::string(VIGO_SOURCE_DIR) + "/configs", dir,
      std::filesystem::copy_options::overwrite_existing | std::filesystem::copy_options::recursive);
  return dir;
}

}  // namespace vigo::test
