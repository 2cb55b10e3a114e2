// What `imutrack run` is told: from the command line, or a TOML file with the same keys (the
// command line wins). Units and defaults on every field.
#pragma once

#include <cstddef>
#include <string>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack::daemon {

struct DaemonConfig {
  std::string device;               ///< serial port path or usb:VID:PID[:SERIAL] (required)
  std::string protocol;             ///< one of decoder_protocols() (required)
  DecoderOptions protocol_options;  ///< the ascii line layout (`columns`)
  int baud = 115200;                ///< serial baud rate
  /// Where clients connect: "127.0.0.1:2948" by default (loopback only; other addresses only
  /// when given), "[::1]:2948", or "unix:/run/imutrack/imutrack.sock".
  std::string listen = "127.0.0.1:2948";
  /// A socket already bound and listening to serve on instead of `listen`: the one systemd
  /// passes to a socket-activated service (take_socket_from_service_manager()); -1: none.
  int listen_fd = -1;
  /// Most clients connected at once; one more is told so and closed. Each costs a few hundred
  /// bytes idle, at most 256 KiB when it does not read (ClientConnection::kOutputBytes).
  std::size_t max_clients = 256;
  /// A client that has read nothing for this long while estimates waited for it is closed, s
  /// (its ?DEVICE count: stalled_clients); until then it loses its oldest lines.
  double client_stall_s = 10.0;
  /// Permission bits of a Unix socket, whatever the umask: owner and group may connect (and so
  /// ?TARE or ?BIAS for everyone); 0666 opens it to every local user.
  unsigned socket_mode = 0660;
  std::string record_path;       ///< sample log of the decoded samples; empty: none
  std::string capture_path;      ///< raw capture of the received bytes; empty: none
  TrackerParams tracker;         ///< integrator, bias, gap limit
  std::string calibration_path;  ///< the calibration file the tracker's bias and matrix came from
  /// What the tracker learned about the sensor (state_file.hpp): read at start when the file
  /// exists and fits this device, written at stop. Empty: none.
  std::string state_path;
  double reconnect_max_s = 2.0;  ///< longest wait between reopen attempts, seconds (backoff cap)
  double bias_rest_s = 2.0;      ///< how long ?BIAS averages the gyro, seconds
  /// ?BIAS refuses the estimate if the gyro's standard deviation over the rest exceeds this,
  /// rad/s (the sensor moved).
  double bias_rest_max_stddev_rad_s = 0.02;
  double flush_interval_s = 1.0;  ///< recordings reach the disk at least this often, seconds
};

}  // namespace imutrack::daemon
