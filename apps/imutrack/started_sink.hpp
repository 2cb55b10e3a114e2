// A live sink the command line started for the daemon (the web view, the MQTT publisher), and
// what to tell the user about it. The command's code sees the daemon's LiveSink only, so it
// builds the same with the feature left out (IMUTRACK_WEB, IMUTRACK_MQTT).
#pragma once

#include <memory>
#include <string>

#include "imutrack/daemon/live_sink.hpp"

namespace imutrack::cli {

struct StartedSink {
  std::unique_ptr<daemon::LiveSink> sink;  ///< null: the options did not ask for one
  std::string where;  ///< "http://127.0.0.1:2949/", "mqtt://127.0.0.1:1883 under imutrack/robot1/"
  explicit operator bool() const { return sink != nullptr; }
};

/// The usage error for a flag of a feature this imutrack was built without.
[[noreturn]] void refuse_feature_not_built(const std::string& flag, const char* feature,
                                           const char* option);

}  // namespace imutrack::cli
