// A file mapped into memory, read-only: the bag and MCAP readers take their records as views of
// it, so that a stored chunk is never copied and reading costs no system call per record.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace imutrack::bags {

class MappedFile {
 public:
  /// Maps path whole. Throws IoError naming it (one that is not a regular file cannot be mapped).
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::string_view bytes() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace imutrack::bags
