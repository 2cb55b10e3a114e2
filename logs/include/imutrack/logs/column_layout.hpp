// Which column of a line of numbers holds what, in which unit: the `--columns` of every command
// that reads samples (a CSV log in another program's layout, the ascii protocol's text lines).
//
//   t:ms,gx:dps,gy:dps,gz:dps,ax:g,ay:g,az:g,_,mx:uT,my:uT,mz:uT
//
// One item per column, in the line's order. Names: t (time), gx gy gz (gyro), ax ay az
// (accelerometer), mx my mz (magnetometer), _ (a column to skip). Each may have a unit after a
// colon; without one, the first (SI) unit of its kind:
//   t     s | ms | us | ns
//   g*    rad/s | dps (also deg/s)
//   a*    m/s2 (also m/s^2) | g | mg                       (g: standard gravity, 9.80665 m/s²)
//   m*    uT | nT | mG | G | arb                           (arb: arbitrary or raw units)
// The gyro is required; accel and mag are all three axes or none. A magnetometer in arbitrary
// units is fine for 9D tracking, which uses the field's direction and its norm relative to the
// one it learned; its unit is kept (mag_unit) so that a log written from it says so.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace imutrack {

/// Where one column's value goes, and the factor to SI.
struct LayoutColumn {
  enum Target : std::uint8_t { skip, time, gyro, accel, mag } target = skip;
  std::uint8_t axis = 0;  ///< 0, 1, 2 for x, y, z
  double to_si = 1.0;     ///< multiply the value by this
};

struct ColumnLayout {
  static constexpr std::size_t kMaxColumns = 64;
  std::array<LayoutColumn, kMaxColumns> columns{};
  std::size_t count = 0;
  std::string prefix;  ///< (ascii lines) required label at the start of the line, may be empty
  bool has_time = false, has_gyro = false, has_accel = false, has_mag = false;
  std::string mag_unit = "uT";  ///< "uT" once converted, or "arbitrary" (arb)
};

/// The unit words, for help texts and diagnostics: "t: s|ms|us|ns; g*: rad/s|dps; ...".
std::string column_unit_words();

/// Parses a column list as above. Throws std::invalid_argument naming the bad item and what was
/// expected.
ColumnLayout parse_column_layout(std::string_view spec);

/// A layout recognised from a CSV header in another program's spelling, and how it was read.
struct RecognisedLayout {
  ColumnLayout layout;
  /// One "name=header [unit]" per column used, e.g. "t=timestamp_ms [ms]": what to print so the
  /// user sees the mapping (and a unit assumed because the name gave none).
  std::string mapping;
};

/// Reads a header's column names the way people spell them (timestamp_ms, gyro_x_dps, GyroX,
/// "Accelerometer Y (g)", acc_z_g, mag_x_uT, wx, ...): a time, three gyro axes, optionally three
/// accel and three mag axes, each with the unit its name carries (SI when it carries none).
/// nullopt when no time or not all three gyro axes are found, or a quantity is found twice.
std::optional<RecognisedLayout> recognise_column_names(const std::vector<std::string>& names);

}  // namespace imutrack
