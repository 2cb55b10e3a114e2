// The daemon's line protocol, in the manner of gpsd's: one JSON object per line, each with a
// "class". The server sends VERSION on connect. Clients send requests:
//   ?WATCH={"enable":true,"rate":R};  stream estimates (class ATT), decimated to R Hz (0: all)
//   ?POLL;    the latest estimate (class POLL, the ATT fields)
//   ?DEVICE;  device, protocol, measured rate, decoder counters, connected or not
//   ?TARE;    report orientations relative to the current one from now on
//   ?BIAS;    re-estimate the gyro bias from the next seconds of rest
// and get back an object of the request's class, or class ERROR with a message (the connection
// stays up). The trailing ';' is optional; a line holds one request. docs/protocol.md has every
// field of every reply.
//
// Every reply is one line of valid JSON: numbers that are not finite are written as null (JSON
// has no NaN), integers as integers at any size (a seq past 2^53 too), and bytes from outside
// that are not UTF-8 as U+FFFD. The replies are built with nlohmann-json; the per-sample ATT line
// is formatted into a fixed buffer with no allocation (integers by std::to_chars, fixed-point
// numbers by the CSV writers' printer, six times faster than fmt's: bench/json_protocol_bench).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "imutrack/tracker/estimate.hpp"

namespace imutrack::daemon {

inline constexpr int kProtocolMajor = 1;
/// 1: ATT/POLL gained bias_sigma, inclination_error, heading_error. 2: ... and scale_error.
/// 3: DEVICE gained stalled_clients, timing.discontinuities and timing.last_discontinuity_s.
inline constexpr int kProtocolMinor = 3;

struct Request {
  enum Kind { watch, poll, device, tare, bias } kind = poll;
  bool watch_enable = true;  ///< ?WATCH's "enable" (default true)
  double watch_rate_hz = 0;  ///< ?WATCH's "rate", Hz (0: every estimate)
};

/// Parses one request line. On failure returns nullopt and sets error to a one-line reason.
std::optional<Request> parse_request(std::string_view line, std::string& error);

/// Longest line any formatter below writes, newline included.
inline constexpr std::size_t kMaxLineBytes = 1024;

/// {"class":"ATT" (or POLL), ...}\n into out (kMaxLineBytes); returns its length. No allocation.
std::size_t format_estimate(char* out, const char* klass, const Estimate& e);

/// A reply under construction; its keys keep the order they were set in ("class" first).
using Reply = nlohmann::ordered_json;
/// The reply as one protocol line, newline included.
std::string to_line(const Reply& reply);
/// {"class":"ERROR","message":...}\n
std::string format_error(std::string_view message);
/// {"class":"VERSION","release":...,"proto_major":1,"proto_minor":1}\n
std::string format_version();

}  // namespace imutrack::daemon
