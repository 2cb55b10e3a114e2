// An ATT or POLL line (docs/protocol.md, written by format_estimate in json_protocol.hpp) read
// back into numbers, for the daemon's clients (`watch`, `demo`, the tests). Null-safe: a field
// the daemon wrote as null (not finite) or that an older daemon does not send reads as NaN (0 for
// the integers), never as an exception.
#pragma once

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace imutrack::daemon {

struct EstimateMessage {
  double time_s = NAN;
  Eigen::Quaterniond q{NAN, NAN, NAN, NAN};  ///< body → world, from "q": [w, x, y, z]
  double roll_deg = NAN, pitch_deg = NAN, yaw_deg = NAN;
  Eigen::Vector3d omega_rad_s{NAN, NAN, NAN};
  Eigen::Vector3d bias_rad_s{NAN, NAN, NAN};
  double bias_sigma_rad_s = NAN;
  double inclination_error_deg = NAN;
  double heading_error_deg = NAN;
  double scale_error = NAN;  ///< a fraction (protocol 1.2)
  std::uint32_t status = 0;
  std::uint64_t seq = 0;
};

/// The number message[key] holds; NaN when it is absent, null or not a number.
double number_field(const nlohmann::json& message, const char* key);
/// The count (a whole number ≥ 0) message[key] holds; 0 when it is absent, null or not one.
std::uint64_t count_field(const nlohmann::json& message, const char* key);
/// The message's "class" ("ATT", "DEVICE", ...); empty when it is not an object or has none.
std::string message_class(const nlohmann::json& message);

/// The estimate an ATT or POLL message holds; nothing for another class, or for what is not a
/// JSON object.
std::optional<EstimateMessage> read_estimate_message(const nlohmann::json& message);

}  // namespace imutrack::daemon
