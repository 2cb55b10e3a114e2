// The parameter table (tracker_param_table.hpp) is the one list of the tracker's parameters:
// validate() checks its ranges, and the command line's flags, the config file's keys, the
// example config and `imutrack params` follow it (Python's attributes: python/tests).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "imutrack/tracker/tracker_param_table.hpp"
#include "imutrack/tracker/tracker_params_check.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

// A value just outside the entry's range (below it; above it when the range is bounded there).
std::vector<double> outside(const TrackerParam& p) {
  std::vector<double> values{p.above_min ? p.min : p.min - 1e-9 * std::max(1.0, std::abs(p.min)),
                             std::numeric_limits<double>::quiet_NaN(),
                             -std::numeric_limits<double>::infinity()};
  if (!p.infinity_allowed) values.push_back(std::numeric_limits<double>::infinity());
  if (std::isfinite(p.max)) values.push_back(p.max * (1 + 1e-9));
  return values;
}

std::string refusal(const TrackerParams& params) {
  try {
    validate(params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ParameterTable, ItHoldsEveryFieldOnceAndTheDefaultsAreWithinTheirRanges) {
  std::set<std::string> names;
  int numbers = 0, drift_numbers = 0;
  for (const auto& p : kTrackerParams) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_FALSE(std::string(p.help).empty()) << p.name;
    if (p.kind != ParamKind::number) continue;
    ++numbers;
    drift_numbers += p.drift_number != nullptr;
    EXPECT_NE(p.number == nullptr, p.drift_number == nullptr) << p.name;
    EXPECT_EQ(p.is_drift(), p.drift_number != nullptr) << p.name;
    EXPECT_EQ(p.why_not(p.value_in(TrackerParams{})), "") << p.name;
  }
  // TrackerParams has five numbers of its own (max_gap_s, the three plausibility bounds and the
  // gyro's range) and DriftCorrectionParams 24 and a switch: a field added there and not here
  // fails this.
  EXPECT_EQ(numbers - drift_numbers, 5);
  EXPECT_EQ(drift_numbers, 24);
  EXPECT_EQ(sizeof(DriftCorrectionParams), 24 * sizeof(double) + sizeof(double));
  // The defaults of what is not a number, as the table shows them, are TrackerParams{}'s.
  const TrackerParams defaults;
  EXPECT_EQ(find_tracker_param("mode")->default_text,
            std::string(tracking_mode_name(defaults.mode)));
  EXPECT_EQ(defaults.integrator, IntegratorOrder::first);
  EXPECT_STREQ(find_tracker_param("integrator")->default_text, "first");
  EXPECT_TRUE(defaults.drift.estimate_bias);
  EXPECT_STREQ(find_tracker_param("drift.estimate_bias")->default_text, "on");
  EXPECT_FALSE(defaults.initial_orientation);
  EXPECT_TRUE(defaults.gyro_bias_rad_s.isZero() && defaults.gyro_matrix.isIdentity());
}

TEST(ParameterTable, ValidateRefusesEachNumberOutsideItsRangeByName) {
  for (const auto& p : kTrackerParams) {
    if (p.kind != ParamKind::number) continue;
    for (const double v : outside(p)) {
      TrackerParams params;
      p.value_in(params) = v;
      EXPECT_EQ(refusal(params).rfind(std::string(p.name) + ": expected " + p.range_text(), 0), 0u)
          << p.name << " = " << v << ": " << refusal(params);
    }
  }
}

nlohmann::json listed_parameters() {
  const auto r = testing::run_imutrack("params --format json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(ParameterTable, ImutrackParamsListsTheTableWithItsDefaults) {
  const nlohmann::json listed = listed_parameters();
  ASSERT_EQ(listed.size(), kTrackerParams.size());
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const TrackerParam& p = kTrackerParams[k];
    EXPECT_EQ(listed[k]["name"], p.name);
    EXPECT_EQ(listed[k]["help"], p.help);
    if (p.kind == ParamKind::number) {
      EXPECT_EQ(listed[k]["default"].get<double>(), p.value_in(TrackerParams{})) << p.name;
    }
    EXPECT_FALSE(listed[k]["flag"].get<std::string>().empty()) << p.name;
  }
}

TEST(ParameterTable, EveryNumberIsAFlagOfReplayAndRunThatRefusesWhatTheTableRefuses) {
  const std::string replay_help = testing::run_imutrack("replay --help").out;
  const std::string run_help = testing::run_imutrack("run --help").out;
  const std::string log =
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B.csv.gz";
  for (const auto& entry : listed_parameters()) {
    const TrackerParam& p = *find_tracker_param(entry["name"].get<std::string>());
    if (p.kind != ParamKind::number) continue;
    std::string flag = entry["flag"];
    if (p.is_drift() && flag.starts_with("--drift ")) {
      // --drift NAME=VALUE: the help lists the name.
      EXPECT_NE(replay_help.find(std::string(p.field_name())), std::string::npos) << p.name;
      flag = "--drift " + std::string(p.field_name()) + "=";
    } else {
      EXPECT_NE(replay_help.find("  " + flag + " "), std::string::npos) << flag;
      EXPECT_NE(run_help.find("  " + flag + " "), std::string::npos) << flag;
      flag += " ";
    }
    std::ostringstream bad;
    bad << (p.above_min ? p.min : p.min - 1);
    const auto r = testing::run_imutrack("replay " + log + " " + flag + bad.str());
    EXPECT_EQ(r.exit_code, 2) << flag << bad.str();
    EXPECT_NE(r.err.find("expected " + p.range_text()), std::string::npos) << r.err;
  }
}

TEST(ParameterTable, EveryNumberIsAConfigKeyOfRunCheckedAsTheTableSays) {
  testing::TempDir dir;
  for (const auto& entry : listed_parameters()) {
    const TrackerParam& p = *find_tracker_param(entry["name"].get<std::string>());
    if (p.kind != ParamKind::number) continue;
    const std::string key = entry["config_key"];
    std::ostringstream toml;
    toml << "device = \"/dev/imutrack-absent\"\nprotocol = \"mip\"\n";
    if (key.starts_with("[drift] ")) {
      toml << "[drift]\n" << key.substr(8);
    } else {
      toml << key;
    }
    toml << " = " << (p.above_min ? p.min : p.min - 1) << "\n";
    const std::string file = dir.write("bad.toml", toml.str());
    const auto r = testing::run_imutrack("run --config " + file);
    EXPECT_EQ(r.exit_code, 2) << key;
    EXPECT_NE(r.err.find(file + ":3"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("expected " + p.range_text()), std::string::npos) << r.err;
  }
}

// The example config's tracking keys, set or commented out, are the defaults: a user who
// uncomments one changes nothing until they change its value.
TEST(ParameterTable, TheExampleConfigShowsTheDefaults) {
  std::map<std::string, const TrackerParam*> by_key;
  for (const auto& entry : listed_parameters()) {
    by_key[entry["config_key"]] = find_tracker_param(entry["name"].get<std::string>());
  }
  std::ifstream example(std::string(IMUTRACK_SOURCE_DIR) + "/apps/imutrack/imutrack.example.toml");
  std::string table;
  int checked = 0;
  for (std::string line; std::getline(example, line);) {
    if (line.starts_with("[")) table = line.substr(1, line.find(']') - 1);
    // "name = value  # help" or, commented out, "# name = value  # help"
    std::istringstream fields(line.starts_with("# ") ? line.substr(2) : line);
    std::string name, equals, value;
    if (!(fields >> name >> equals >> value) || equals != "=") continue;
    const auto found = by_key.find(table.empty() ? name : "[" + table + "] " + name);
    if (found == by_key.end() || found->second->kind != ParamKind::number) continue;
    EXPECT_EQ(std::stod(value), found->second->value_in(TrackerParams{})) << line;
    ++checked;
  }
  EXPECT_GE(checked, 9);
}

}  // namespace
}  // namespace imutrack
