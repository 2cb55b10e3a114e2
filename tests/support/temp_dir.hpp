// A fresh directory under the system's temp dir for one test, removed with everything in it.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace imutrack::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// Path of a file inside the directory.
  std::string file(std::string_view name) const;
  /// Writes text to a file inside the directory and returns its path.
  std::string write(std::string_view name, std::string_view text) const;
  const std::filesystem::path& path() const { return path_; }
  /// Writes text gzip-compressed; returns its path.
  std::string write_gz(std::string_view name, std::string_view text) const;

 private:
  std::filesystem::path path_;
};

/// Whole content of a file (plain).
std::string read_file(const std::string& path);

}  // namespace imutrack::testing
