// How the MCAP writer compresses its chunks: zstd, the compression rosbag2 and Foxglove write,
// with IMUTRACK_BAG_COMPRESSION; stored without it.
#pragma once

#include <string>
#include <string_view>

namespace imutrack::bags {

/// "zstd", or "" (stored).
std::string_view chunk_compression_written();

/// records compressed as chunk_compression_written() says, into out (its capacity reused).
void compress_chunk(std::string_view records, std::string& out);

}  // namespace imutrack::bags
