#include "share_data.hpp"

#include <filesystem>
#include <system_error>

namespace imutrack::cli {

std::string share_data_path(const std::string& relative) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "imutrack" / relative;
    if (std::filesystem::exists(installed, ec)) return installed.string();
  }
  return std::string(IMUTRACK_SOURCE_DIR) + "/" + relative;
}

}  // namespace imutrack::cli
