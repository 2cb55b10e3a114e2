#include "imutrack/calibration/calibration_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/output_file.hpp"

namespace imutrack {

namespace {

using nlohmann::json;

json to_json(const SensorCalibration& s) {
  json matrix = json::array();
  for (int r = 0; r < 3; ++r) matrix.push_back({s.matrix(r, 0), s.matrix(r, 1), s.matrix(r, 2)});
  return {{"bias", {s.bias.x(), s.bias.y(), s.bias.z()}}, {"matrix", matrix}};
}

double number(const json& j, const std::string& path, const std::string& field) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) {
    throw IoError::in_file(path, field + ": expected a finite number, got " + j.dump());
  }
  return j.get<double>();
}

SensorCalibration sensor_from_json(const json& j, const std::string& path,
                                   const std::string& name) {
  SensorCalibration s;
  if (!j.is_object())
    throw IoError::in_file(path, name + ": expected an object with bias and matrix");
  const json& bias = j.value("bias", json());
  if (!bias.is_array() || bias.size() != 3) {
    throw IoError::in_file(path, name + ".bias: expected an array of 3 numbers");
  }
  for (int i = 0; i < 3; ++i)
    s.bias[i] = number(bias[i], path, name + ".bias[" + std::to_string(i) + "]");
  const json& matrix = j.value("matrix", json());
  if (!matrix.is_array() || matrix.size() != 3) {
    throw IoError::in_file(path, name + ".matrix: expected 3 rows of 3 numbers");
  }
  for (int r = 0; r < 3; ++r) {
    if (!matrix[r].is_array() || matrix[r].size() != 3) {
      throw IoError::in_file(path, name + ".matrix: expected 3 rows of 3 numbers");
    }
    for (int c = 0; c < 3; ++c) {
      s.matrix(r, c) =
          number(matrix[r][c], path,
                 name + ".matrix[" + std::to_string(r) + "][" + std::to_string(c) + "]");
    }
  }
  return s;
}

}  // namespace

void write_calibration_file(const std::string& path, const Calibration& c) {
  json j = {{"format", kCalibrationFormat}, {"version", kCalibrationVersion}};
  if (c.gyro) j["gyro"] = to_json(*c.gyro);
  if (c.accel) j["accel"] = to_json(*c.accel);
  if (c.mag) j["mag"] = to_json(*c.mag);
  if (!c.noise.empty()) j["noise"] = c.noise;
  j["source"] = {{"input", c.source_input}, {"time", c.source_time}, {"method", c.source_method}};
  write_file_replacing(path, j.dump(2) + "\n");
}

Calibration read_calibration_file(const std::string& path) {
  refuse_impossible_path(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError::in_file(path, "cannot open the calibration file");
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw IoError::in_file(path, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kCalibrationFormat) {
    throw IoError::in_file(path, "format: expected \"imutrack-calibration\"");
  }
  if (j.value("version", 0) != kCalibrationVersion) {
    throw IoError::in_file(path, "version: expected 1, got " + j.value("version", json()).dump());
  }
  Calibration c;
  if (j.contains("gyro")) c.gyro = sensor_from_json(j["gyro"], path, "gyro");
  if (j.contains("accel")) c.accel = sensor_from_json(j["accel"], path, "accel");
  if (j.contains("mag")) c.mag = sensor_from_json(j["mag"], path, "mag");
  if (j.contains("noise")) {
    if (!j["noise"].is_object()) throw IoError::in_file(path, "noise: expected an object");
    for (const auto& [key, value] : j["noise"].items())
      c.noise[key] = number(value, path, "noise." + key);
  }
  if (j.contains("source") && j["source"].is_object()) {
    c.source_input = j["source"].value("input", "");
    c.source_time = j["source"].value("time", "");
    c.source_method = j["source"].value("method", "");
  }
  return c;
}

}  // namespace imutrack
