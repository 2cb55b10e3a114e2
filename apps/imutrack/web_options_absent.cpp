// `--http` in an imutrack built without the web view (IMUTRACK_WEB=OFF): the flags are there, so
// that a config file or a script written for a full build gets a clear refusal, not "unknown".
#include "cli_values.hpp"
#include "web_options.hpp"

namespace imutrack::cli {

void add_web_options(CLI::App& cmd, WebOptions& o, const std::string& default_address) {
  o.default_address = default_address;
  o.http = cmd.add_option("--http", o.address, "Not built: the live 3D view (IMUTRACK_WEB=OFF)")
               ->expected(0, 1);
  cmd.add_option("--http-rate", o.rate_hz, "Not built (IMUTRACK_WEB=OFF)");
}

StartedSink start_web_view(const WebOptions& o) {
  if (o.http == nullptr || o.http->count() == 0) return {};
  refuse_feature_not_built("--http", "the web view", "IMUTRACK_WEB");
}

}  // namespace imutrack::cli
