#include "web_options.hpp"

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/web/live_view.hpp"
#include "number_validators.hpp"
#include "share_data.hpp"

namespace imutrack::cli {

void add_web_options(CLI::App& cmd, WebOptions& o, const std::string& default_address) {
  o.default_address = default_address;
  o.http =
      cmd.add_option("--http", o.address,
                     "Serve the live 3D view on HOST:PORT (without a value: " + default_address +
                         "; loopback unless another host is given)")
          ->expected(0, 1);
  cmd.add_option("--http-rate", o.rate_hz,
                 "Most estimates a second sent to each page of the web view (default 30)")
      ->check(positive_number);
}

StartedSink start_web_view(const WebOptions& o) {
  if (o.http == nullptr || o.http->count() == 0) return {};
  web::LiveViewConfig config;
  config.address = o.address.empty() ? o.default_address : o.address;
  config.page_dir = share_data_path("web/page");
  config.three_js_path = IMUTRACK_THREE_JS;
  config.rate_hz = o.rate_hz;
  try {
    auto view = std::make_unique<web::LiveView>(config);
    std::string url = view->url();
    return {std::move(view), std::move(url)};
  } catch (const OptionError& e) {
    // A bad address is refused as before the daemon listens: an error, as one it cannot bind.
    throw IoError(e.spelled([](std::string_view) { return std::string("--http"); }));
  }
}

}  // namespace imutrack::cli
