#include "imutrack/tracker/tracker_param_table.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace imutrack {

namespace {

// The shortest text that reads back as v (3, 0.035, 2e-05, 1000).
std::string shortest(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

std::string with_unit(double v, const char* unit) {
  return *unit ? shortest(v) + " " + unit : shortest(v);
}

}  // namespace

std::string TrackerParam::range_text() const {
  if (max == kUnbounded) {
    const std::string no_limit = infinity_allowed ? " (inf: no limit)" : "";
    const std::string what = infinity_allowed ? "a number" : "a finite number";
    return above_min ? what + " above " + with_unit(min, unit) + no_limit
                     : what + " of " + with_unit(min, unit) + " or more" + no_limit;
  }
  return "a finite number from " + shortest(min) + " to " + with_unit(max, unit);
}

std::string TrackerParam::why_not(double value) const {
  const bool within = (std::isfinite(value) || (infinity_allowed && value == kUnbounded)) &&
                      (above_min ? value > min : value >= min) && value <= max;
  if (within) return {};
  std::ostringstream got;
  got << value;
  return std::string(name) + ": expected " + range_text() + ", got " + got.str();
}

std::string TrackerParam::default_value_text() const {
  return kind == ParamKind::number ? shortest(value_in(TrackerParams{})) : default_text;
}

const TrackerParam* find_tracker_param(std::string_view name) {
  for (const auto& p : kTrackerParams) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

const TrackerParam* find_drift_number(std::string_view field_name) {
  for (const auto& p : kTrackerParams) {
    if (p.drift_number && p.field_name() == field_name) return &p;
  }
  return nullptr;
}

std::string drift_number_names() {
  std::string names;
  for (const auto& p : kTrackerParams) {
    if (p.drift_number) names += (names.empty() ? "" : ", ") + std::string(p.field_name());
  }
  return names;
}

}  // namespace imutrack
