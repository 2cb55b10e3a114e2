// Debian's MQTT broker (/usr/sbin/mosquitto) on a free loopback port of its own, anonymous and
// without persistence, for the MQTT tests and the daemon_latency benchmark: started by the
// constructor, stopped and started again at will, stopped by the destructor.
#pragma once

#include <sys/types.h>

#include <string>

#include "support/temp_dir.hpp"

namespace imutrack::testing {

/// A loopback TCP port that was free a moment ago.
int free_loopback_port();

class MosquittoBroker {
 public:
  /// Whether the broker is installed (the benchmark skips MQTT without it).
  static bool installed();

  /// Starts the broker and waits until it accepts connections. Throws std::runtime_error if it
  /// does not within 10 s.
  MosquittoBroker();
  ~MosquittoBroker();
  MosquittoBroker(const MosquittoBroker&) = delete;
  MosquittoBroker& operator=(const MosquittoBroker&) = delete;

  void start();
  void stop();  ///< SIGTERM, and waits for it
  std::string url() const { return "mqtt://127.0.0.1:" + std::to_string(port_); }
  int port() const { return port_; }

 private:
  TempDir dir_;
  int port_;
  std::string config_;
  pid_t pid_ = -1;
};

}  // namespace imutrack::testing
