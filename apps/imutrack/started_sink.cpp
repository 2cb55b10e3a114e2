#include "started_sink.hpp"

#include "cli_values.hpp"

namespace imutrack::cli {

void refuse_feature_not_built(const std::string& flag, const char* feature, const char* option) {
  throw UsageError(flag + ": this imutrack was built without " + feature + " (configure with -D" +
                   option + "=ON)");
}

}  // namespace imutrack::cli
