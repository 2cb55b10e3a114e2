#include "imutrack/daemon/state_file.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/logs/utc_time.hpp"

namespace imutrack::daemon {

namespace {

using Json = nlohmann::json;

Json vector_json(const Eigen::Vector3d& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

// The field `key` of `object`, of the kind `is` tells; else an IoError naming it.
template <typename Test>
const Json& field(const std::string& path, const Json& object, const std::string& name,
                  const char* key, Test is, const char* expected) {
  const auto it = object.find(key);
  if (it == object.end() || !is(*it)) {
    throw IoError::in_file(path, name + key + ": expected " + expected);
  }
  return *it;
}

double number(const std::string& path, const Json& object, const std::string& name,
              const char* key) {
  return field(
             path, object, name, key, [](const Json& j) { return j.is_number(); }, "a number")
      .get<double>();
}

bool is_vector3(const Json& v) {
  return v.is_array() && v.size() == 3 &&
         std::all_of(v.begin(), v.end(), [](const Json& x) { return x.is_number(); });
}

Eigen::Vector3d to_vector3(const Json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

Eigen::Vector3d vector3(const std::string& path, const Json& object, const std::string& name,
                        const char* key) {
  return to_vector3(field(path, object, name, key, is_vector3, "three numbers"));
}

std::string text(const std::string& path, const Json& object, const char* key) {
  return field(
             path, object, "", key, [](const Json& j) { return j.is_string(); }, "a string")
      .get<std::string>();
}

Json parse(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError::in_file(path, "cannot open the state file");
  std::stringstream bytes;
  bytes << in.rdbuf();
  Json j = Json::parse(bytes.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw IoError::in_file(path, "not a state file (expected a JSON object)");
  return j;
}

LearnedSensor read_learned(const std::string& path, const Json& j) {
  const Json& l = field(
      path, j, "", "learned", [](const Json& v) { return v.is_object(); }, "an object");
  const std::string at = "learned.";
  return {vector3(path, l, at, "gyro_bias_rad_s"), number(path, l, at, "bias_sigma_rad_s"),
          number(path, l, at, "gyro_noise_rad_s"), number(path, l, at, "gyro_scale_error"),
          number(path, l, at, "gyro_scale_sigma")};
}

Eigen::Matrix3d read_matrix(const std::string& path, const Json& calibration) {
  const Json& rows = field(
      path, calibration, "calibration.", "gyro_matrix",
      [](const Json& v) {
        return v.is_array() && v.size() == 3 && std::all_of(v.begin(), v.end(), is_vector3);
      },
      "three rows of three numbers");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = to_vector3(rows[r]).transpose();
  return m;
}

}  // namespace

SavedState state_to_save(const DaemonConfig& config, const TrackerState& state) {
  return {utc_now_iso8601(),
          config.device,
          config.protocol,
          state.counters.samples,
          config.tracker.gyro_bias_rad_s,
          config.tracker.gyro_matrix,
          learned_sensor(state)};
}

SavedState read_state_file(const std::string& path) {
  const Json j = parse(path);
  const auto version = j.find("imutrack_state");
  if (version == j.end() || *version != SavedState::kFormatVersion) {
    throw IoError::in_file(path, "imutrack_state: expected " +
                                     std::to_string(SavedState::kFormatVersion) +
                                     " (not a state file of this version)");
  }
  SavedState s;
  s.saved_utc = text(path, j, "saved");
  s.device = text(path, j, "device");
  s.protocol = text(path, j, "protocol");
  s.samples = field(
                  path, j, "", "samples", [](const Json& v) { return v.is_number_unsigned(); },
                  "a whole number of 0 or more")
                  .get<std::uint64_t>();
  const Json& c = field(
      path, j, "", "calibration", [](const Json& v) { return v.is_object(); }, "an object");
  s.calibration_bias_rad_s = vector3(path, c, "calibration.", "gyro_bias_rad_s");
  s.gyro_matrix = read_matrix(path, c);
  s.learned = read_learned(path, j);
  return s;
}

void write_state_file(const std::string& path, const SavedState& s) {
  const LearnedSensor& l = s.learned;
  Json matrix = Json::array();
  for (int r = 0; r < 3; ++r) matrix.push_back(vector_json(s.gyro_matrix.row(r).transpose()));
  const Json j = {
      {"imutrack_state", SavedState::kFormatVersion},
      {"saved", s.saved_utc},
      {"device", s.device},
      {"protocol", s.protocol},
      {"samples", s.samples},
      {"calibration",
       {{"gyro_bias_rad_s", vector_json(s.calibration_bias_rad_s)}, {"gyro_matrix", matrix}}},
      {"learned",
       {{"gyro_bias_rad_s", vector_json(l.gyro_bias_rad_s)},
        {"bias_sigma_rad_s", l.bias_sigma_rad_s},
        {"gyro_noise_rad_s", l.gyro_noise_rad_s},
        {"gyro_scale_error", l.gyro_scale_error},
        {"gyro_scale_sigma", l.gyro_scale_sigma}}}};
  OutputFile out(path, OutputMode::replace);
  out.write_all(j.dump(2) + "\n");
  out.commit();
}

std::string why_not_for(const SavedState& saved, const DaemonConfig& config) {
  if (saved.device != config.device)
    return "it was saved for device " + saved.device + ", not " + config.device;
  if (saved.protocol != config.protocol)
    return "it was saved for protocol " + saved.protocol + ", not " + config.protocol;
  if (saved.calibration_bias_rad_s != config.tracker.gyro_bias_rad_s ||
      saved.gyro_matrix != config.tracker.gyro_matrix)
    return "it was saved with another gyro calibration (bias or matrix)";
  return why_not_start_from(saved.learned, config.tracker);
}

}  // namespace imutrack::daemon
