// What a bag or MCAP file says it holds in its own index, read without reading its messages:
// MCAP's summary section (schemas, channels, and each channel's message count in its
// statistics, when it has them), a bag's index section (connection records, and each
// connection's count in the chunk info records). It lets the samples be read in one pass. A
// file without such an index (a recorder that never closed it), or one whose index does not add
// up, has none here: its messages are then counted one by one (read_log_contents), which also
// finds what is wrong with them.
#pragma once

#include <optional>
#include <string>

#include "imutrack/bags/topic_statistics.hpp"

namespace imutrack::bags {

/// The topics and their message counts (nothing else of TopicStatistics is filled in), in the
/// order the index names them. Throws IoError only for a file that cannot be opened.
std::optional<LogContents> read_log_index(const std::string& path);

}  // namespace imutrack::bags
