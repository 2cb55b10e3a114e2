// A DEVICE line (docs/protocol.md, written by Daemon::device_report) read back into typed fields,
// for the daemon's clients (`watch`, `demo`, the tests). Null-safe as estimate_message.hpp is: a
// field that is absent, null or of another type reads as NaN, 0, false or "", never as an
// exception, so an older or newer daemon's report is shown as far as it goes.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace imutrack::daemon {

struct DeviceMessage {
  std::string path;      ///< the --device given
  std::string protocol;  ///< the protocol decoded
  std::string backend;   ///< the port as opened ("" while not connected)
  bool connected = false;
  double rate_hz = NAN;  ///< measured from the samples' times (NaN before any)
  std::uint64_t samples = 0, reconnects = 0, out_of_order = 0;
  std::uint64_t frames = 0, checksum_errors = 0, bytes_skipped = 0;  ///< the decoder's
  std::uint64_t unknown_messages = 0, truncated_frames = 0;          ///< the decoder's
  std::string mode;  ///< the tracker's mode: gyro, 6d, 9d, or auto until the first sample
  std::uint64_t clients = 0, refused_clients = 0, stalled_clients = 0, dropped_lines = 0;
  std::string record;   ///< the sample log being written ("" if none)
  std::string capture;  ///< the raw capture being written ("" if none)
  std::uint64_t recorded_rows = 0;
  std::string timing_from;  ///< where the samples' times come from: "device clock" or "arrivals"
  std::string error;        ///< why the device cannot be opened, while it cannot
};

/// The report a DEVICE message holds; nothing for another class, or for what is not a JSON
/// object.
std::optional<DeviceMessage> read_device_message(const nlohmann::json& message);

}  // namespace imutrack::daemon
