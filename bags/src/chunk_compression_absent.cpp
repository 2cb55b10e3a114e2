// Built with IMUTRACK_BAG_COMPRESSION=OFF: chunks are written stored.
#include "imutrack/bags/chunk_compression.hpp"

namespace imutrack::bags {

std::string_view chunk_compression_written() {
  return "";
}

void compress_chunk(std::string_view records, std::string& out) {
  out.assign(records);
}

}  // namespace imutrack::bags
