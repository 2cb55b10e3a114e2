// The web view as the tests run it: on a free loopback port, with the source tree's page and
// Debian's three.js.
#pragma once

#include <string>

#include "imutrack/web/live_view.hpp"

namespace imutrack::testing {

inline web::LiveViewConfig local_view() {
  web::LiveViewConfig c;
  c.address = "127.0.0.1:0";
  c.page_dir = std::string(IMUTRACK_SOURCE_DIR) + "/web/page";
  c.three_js_path = IMUTRACK_THREE_JS;
  return c;
}

/// The port the view bound: its URL is http://127.0.0.1:PORT/.
inline int port_of(const web::LiveView& view) {
  return std::stoi(view.url().substr(view.url().rfind(':') + 1));
}

}  // namespace imutrack::testing
