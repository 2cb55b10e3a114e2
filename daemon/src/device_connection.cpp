#include "imutrack/daemon/device_connection.hpp"

#include "imutrack/drivers/serial/serial_port.hpp"

namespace imutrack::daemon {

DeviceConnection::DeviceConnection(const DaemonConfig& config)
    : config_(config), schedule_(config.reconnect_max_s) {}

DeviceConnection::~DeviceConnection() = default;

void DeviceConnection::open() {
  auto port = open_serial_port(config_.device, config_.baud);
  decoder_ = make_decoder(config_.protocol, config_.protocol_options);
  port_ = std::move(port);
  sniffer_ = std::make_unique<ProtocolSniffer>();
  bytes_ = samples_ = 0;
}

void DeviceConnection::close(double now_s) {
  past_counters_ += decoder_->counters();
  port_.reset();
  decoder_.reset();
  schedule_.lost(now_s);
}

void DeviceConnection::note_bytes(std::span<const std::uint8_t> bytes, double host_time_s) {
  bytes_ += bytes.size();
  if (sniffer_ && bytes_ <= kSniffedBytes) sniffer_->feed(bytes, host_time_s);
}

DecoderCounters DeviceConnection::counters() const {
  DecoderCounters c = past_counters_;
  if (decoder_) c += decoder_->counters();
  return c;
}

std::string DeviceConnection::sniffed_protocol(double listened_s) const {
  return sniffer_ ? sniffer_->best(listened_s).protocol : std::string();
}

}  // namespace imutrack::daemon
