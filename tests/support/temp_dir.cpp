#include "support/temp_dir.hpp"

#include <zlib.h>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace imutrack::testing {

TempDir::TempDir() {
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() / ("imutrack-test-" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::string TempDir::file(std::string_view name) const {
  return (path_ / name).string();
}

std::string TempDir::write(std::string_view name, std::string_view text) const {
  const std::string p = file(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string TempDir::write_gz(std::string_view name, std::string_view text) const {
  const std::string p = file(name);
  gzFile f = gzopen(p.c_str(), "wb");
  if (!f || gzwrite(f, text.data(), static_cast<unsigned>(text.size())) !=
                static_cast<int>(text.size())) {
    throw std::runtime_error("cannot write " + p);
  }
  gzclose(f);
  return p;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace imutrack::testing
