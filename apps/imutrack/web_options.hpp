// `--http [ADDR]` and `--http-rate`, shared by `run` and `demo`: the daemon's web page
// (web/live_view.hpp), its files found beside the executable or in the source tree.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "started_sink.hpp"

namespace imutrack::cli {

struct WebOptions {
  CLI::Option* http = nullptr;  ///< given or not
  std::string address;          ///< as given; empty: default_address
  std::string default_address;  ///< where --http without a value listens
  double rate_hz = 30.0;        ///< --http-rate, Hz
};

void add_web_options(CLI::App& cmd, WebOptions& options, const std::string& default_address);

/// The web view the options ask for (nullptr: none). Throws IoError (port in use, files missing).
/// The web view, when --http was given; where = its URL.
StartedSink start_web_view(const WebOptions& options);

}  // namespace imutrack::cli
