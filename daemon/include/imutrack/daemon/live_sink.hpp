// What else the daemon feeds besides its line-protocol clients: the web view and the MQTT
// publisher (web/, mqtt/) are LiveSinks. They get the same lines the protocol's clients get, in
// the daemon's loop, and carry them on from threads of their own: a sink copies a line into a
// buffer it owns and returns, so no browser or broker, however slow or gone, holds up the loop.
#pragma once

#include <string_view>

#include "imutrack/tracker/estimate.hpp"

namespace imutrack::daemon {

class LiveSink {
 public:
  virtual ~LiveSink() = default;
  /// Every estimate, with the ATT line the protocol's clients get for it (json_protocol.hpp,
  /// newline included; valid until return). Called once per sample: must not block, allocate,
  /// log or throw.
  virtual void on_estimate(const Estimate& estimate, std::string_view att_line) noexcept = 0;
  /// The DEVICE reply (docs/protocol.md), once a flush interval (DaemonConfig::flush_interval_s)
  /// and whenever the device comes or goes. Must not block or throw.
  virtual void on_device(std::string_view device_line) noexcept = 0;
};

}  // namespace imutrack::daemon
