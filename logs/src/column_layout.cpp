#include "imutrack/logs/column_layout.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <initializer_list>
#include <numbers>
#include <stdexcept>

namespace imutrack {

namespace {

constexpr double kStandardGravity_m_s2 = 9.80665;  // the "g" of accelerometer datasheets
constexpr double kDegToRad = std::numbers::pi / 180.0;

struct Unit {
  std::string_view name;
  double to_si;
};
// The first unit of each kind is its SI one, the default.
constexpr Unit kTimeUnits[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}};
constexpr Unit kGyroUnits[] = {{"rad/s", 1.0}, {"dps", kDegToRad}, {"deg/s", kDegToRad}};
constexpr Unit kAccelUnits[] = {{"m/s2", 1.0},
                                {"m/s^2", 1.0},
                                {"g", kStandardGravity_m_s2},
                                {"mg", kStandardGravity_m_s2 * 1e-3}};
// 1 G = 100 µT; "arb": arbitrary units, kept as they are.
constexpr Unit kMagUnits[] = {{"uT", 1.0}, {"nT", 1e-3}, {"mG", 0.1}, {"G", 100.0}, {"arb", 1.0}};

template <std::size_t N>
std::string unit_list(const Unit (&units)[N]) {
  std::string list;
  for (const Unit& u : units) list += (list.empty() ? "" : "|") + std::string(u.name);
  return list;
}

template <std::size_t N>
double unit_factor(std::string_view column, std::string_view unit, const Unit (&units)[N]) {
  if (unit.empty()) return units[0].to_si;
  for (const Unit& u : units) {
    if (unit == u.name) return u.to_si;
  }
  throw std::invalid_argument("column " + std::string(column) + ": unit \"" + std::string(unit) +
                              "\" is not one of " + unit_list(units));
}

LayoutColumn::Target target_of(char group) {
  return group == 'g' ? LayoutColumn::gyro : group == 'a' ? LayoutColumn::accel : LayoutColumn::mag;
}

}  // namespace

std::string column_unit_words() {
  return "t: " + unit_list(kTimeUnits) + "; gx gy gz: " + unit_list(kGyroUnits) +
         "; ax ay az: " + unit_list(kAccelUnits) + "; mx my mz: " + unit_list(kMagUnits);
}

ColumnLayout parse_column_layout(std::string_view spec) {
  ColumnLayout layout;
  unsigned axes[3] = {0, 0, 0};  // bits x, y, z seen, for gyro, accel and mag
  for (std::size_t start = 0; start <= spec.size();) {
    const std::size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string_view item = spec.substr(start, comma - start);
    start = comma + 1;
    if (layout.count == ColumnLayout::kMaxColumns) {
      throw std::invalid_argument("more than " + std::to_string(ColumnLayout::kMaxColumns) +
                                  " columns");
    }
    const std::size_t colon = item.find(':');
    const std::string_view name = item.substr(0, colon);
    const std::string_view unit = colon == std::string_view::npos ? "" : item.substr(colon + 1);
    LayoutColumn c;
    if (name == "_") {
      c.target = LayoutColumn::skip;
    } else if (name == "t") {
      c.target = LayoutColumn::time;
      c.to_si = unit_factor(name, unit, kTimeUnits);
      if (layout.has_time) throw std::invalid_argument("column t appears twice");
      layout.has_time = true;
    } else if (name.size() == 2 && std::strchr("gam", name[0]) && std::strchr("xyz", name[1])) {
      c.axis = static_cast<std::uint8_t>(name[1] - 'x');
      c.target = target_of(name[0]);
      const int group = name[0] == 'g' ? 0 : name[0] == 'a' ? 1 : 2;
      if (axes[group] & (1u << c.axis)) {
        throw std::invalid_argument("column " + std::string(name) + " appears twice");
      }
      axes[group] |= 1u << c.axis;
      if (c.target == LayoutColumn::gyro) {
        c.to_si = unit_factor(name, unit, kGyroUnits);
        layout.has_gyro = true;
      } else if (c.target == LayoutColumn::accel) {
        c.to_si = unit_factor(name, unit, kAccelUnits);
        layout.has_accel = true;
      } else {
        c.to_si = unit_factor(name, unit, kMagUnits);
        if (unit == "arb") layout.mag_unit = "arbitrary";
        layout.has_mag = true;
      }
    } else {
      throw std::invalid_argument("column \"" + std::string(item) +
                                  "\": expected t, gx..gz, ax..az, mx..mz or _, with an optional "
                                  ":unit (" +
                                  column_unit_words() + ")");
    }
    layout.columns[layout.count++] = c;
  }
  if (axes[0] != 7) throw std::invalid_argument("the columns need gx, gy and gz");
  if (axes[1] != 0 && axes[1] != 7) throw std::invalid_argument("accel needs ax, ay and az");
  if (axes[2] != 0 && axes[2] != 7) throw std::invalid_argument("mag needs mx, my and mz");
  return layout;
}

namespace {

// A header name as lower-case words: "Gyroscope X (deg/s)" -> gyroscope x deg s,
// "gyroX_dps" -> gyro x dps, "acc_z_m/s²" -> acc z m s 2, "mag_x_µT" -> mag x ut.
std::vector<std::string> words_of(std::string_view name) {
  std::vector<std::string> words;
  std::string word;
  const auto flush = [&] {
    if (!word.empty()) words.push_back(word);
    word.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    // UTF-8: µ (C2 B5) and μ (CE BC) as u, ² (C2 B2) as 2, ° (C2 B0) as the word deg.
    if (i + 1 < name.size() && (c == 0xC2 || c == 0xCE)) {
      const unsigned char d = static_cast<unsigned char>(name[i + 1]);
      if ((c == 0xC2 && d == 0xB5) || (c == 0xCE && d == 0xBC)) {
        word += 'u';
        ++i;
        continue;
      }
      if (c == 0xC2 && d == 0xB2) {
        flush();
        words.push_back("2");
        ++i;
        continue;
      }
      if (c == 0xC2 && d == 0xB0) {
        flush();
        words.push_back("deg");
        ++i;
        continue;
      }
    }
    if (std::isalnum(c)) {
      // camelCase: a capital after a small letter starts a word (gyroX, AccelY), but not after a
      // single letter: that is a unit (uT, mG).
      if (std::isupper(c) && word.size() >= 2 &&
          std::islower(static_cast<unsigned char>(name[i - 1])))
        flush();
      word += static_cast<char>(std::tolower(c));
    } else {
      flush();
    }
  }
  flush();
  return words;
}

enum class Quantity { none, time, gyro, accel, mag };

Quantity quantity_word(std::string_view w) {
  for (const char* t : {"t", "time", "timestamp", "ts", "stamp"})
    if (w == t) return Quantity::time;
  for (const char* g :
       {"g", "gyro", "gyr", "gyroscope", "w", "omega", "angular", "rot", "rotation"})
    if (w == g) return Quantity::gyro;
  for (const char* a : {"a", "acc", "accel", "accelerometer", "acceleration", "linear"})
    if (w == a) return Quantity::accel;
  for (const char* m : {"m", "mag", "magn", "magnetometer", "magnetic", "compass"})
    if (w == m) return Quantity::mag;
  return Quantity::none;
}

bool filler_word(std::string_view w) {
  for (const char* f : {"velocity", "rate", "field", "imu", "sensor", "value"})
    if (w == f) return true;
  return false;
}

// The unit the words after the quantity and axis name, as one of the layout's unit words; ""
// for none; nullopt for words that are no unit of this quantity.
std::optional<std::string_view> unit_of(Quantity q, const std::vector<std::string>& words) {
  std::string joined;
  for (const auto& w : words) joined += (joined.empty() ? "" : "/") + w;
  if (joined.empty()) return "";
  struct Spelling {
    const char* text;
    const char* unit;
  };
  static constexpr Spelling kTime[] = {{"s", "s"},   {"sec", "s"},   {"seconds", "s"},
                                       {"ms", "ms"}, {"msec", "ms"}, {"millis", "ms"},
                                       {"us", "us"}, {"usec", "us"}, {"micros", "us"},
                                       {"ns", "ns"}, {"nsec", "ns"}, {"nanos", "ns"}};
  static constexpr Spelling kGyro[] = {{"rad/s", "rad/s"},   {"rads", "rad/s"}, {"radps", "rad/s"},
                                       {"rad/sec", "rad/s"}, {"dps", "dps"},    {"deg/s", "dps"},
                                       {"degs", "dps"},      {"degps", "dps"},  {"deg/sec", "dps"},
                                       {"deg", "dps"}};
  static constexpr Spelling kAccel[] = {{"m/s/2", "m/s2"}, {"m/s2", "m/s2"},  {"ms2", "m/s2"},
                                        {"mps2", "m/s2"},  {"m/s/s", "m/s2"}, {"g", "g"},
                                        {"mg", "mg"}};
  static constexpr Spelling kMag[] = {{"ut", "uT"},  {"microtesla", "uT"}, {"nt", "nT"},
                                      {"mg", "mG"},  {"mgauss", "mG"},     {"g", "G"},
                                      {"gauss", "G"}};
  const auto find = [&](const auto& table) -> std::optional<std::string_view> {
    for (const Spelling& s : table)
      if (joined == s.text) return s.unit;
    return std::nullopt;
  };
  switch (q) {
    case Quantity::time:
      return find(kTime);
    case Quantity::gyro:
      return find(kGyro);
    case Quantity::accel:
      return find(kAccel);
    case Quantity::mag:
      return find(kMag);
    case Quantity::none:
      break;
  }
  return std::nullopt;
}

struct ReadName {
  Quantity quantity = Quantity::none;
  int axis = -1;  ///< 0, 1, 2; -1 for time
  std::string_view unit;
};

// What one header name holds, if it reads as a time or an axis of a vector with a unit.
std::optional<ReadName> read_name(std::string_view name) {
  const std::vector<std::string> words = words_of(name);
  ReadName r;
  std::vector<std::string> rest;
  for (const std::string& w : words) {
    if (r.quantity == Quantity::none) {
      if (const Quantity q = quantity_word(w); q != Quantity::none) {
        r.quantity = q;
        continue;
      }
      // gx, accx, magz, gyroy: a quantity word with its axis letter on the end.
      if (w.size() >= 2 && std::strchr("xyz", w.back())) {
        const Quantity q = quantity_word(std::string_view(w).substr(0, w.size() - 1));
        if (q != Quantity::none && q != Quantity::time) {
          r.quantity = q;
          r.axis = w.back() - 'x';
          continue;
        }
      }
      if (filler_word(w)) continue;
      return std::nullopt;  // a word before the quantity that is none: another column
    }
    if (r.quantity != Quantity::time && r.axis < 0 && w.size() == 1 && std::strchr("xyz", w[0])) {
      r.axis = w[0] - 'x';
      continue;
    }
    if (filler_word(w) || quantity_word(w) == r.quantity) continue;  // linear acceleration
    rest.push_back(w);
  }
  if (r.quantity == Quantity::none) return std::nullopt;
  if ((r.quantity == Quantity::time) != (r.axis < 0)) return std::nullopt;
  const auto unit = unit_of(r.quantity, rest);
  if (!unit) return std::nullopt;
  r.unit = *unit;
  return r;
}

}  // namespace

std::optional<RecognisedLayout> recognise_column_names(const std::vector<std::string>& names) {
  // The columns found for t and each axis of g, a, m: index into names, or -1.
  int time_column = -1;
  int axis_column[3][3] = {{-1, -1, -1}, {-1, -1, -1}, {-1, -1, -1}};
  std::vector<ReadName> read(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto r = read_name(names[i]);
    if (!r) continue;
    read[i] = *r;
    int& slot = r->quantity == Quantity::time
                    ? time_column
                    : axis_column[static_cast<int>(r->quantity) - 2][r->axis];
    if (slot >= 0) return std::nullopt;  // two columns claim one quantity: say nothing
    slot = static_cast<int>(i);
  }
  if (time_column < 0) return std::nullopt;
  for (int axis = 0; axis < 3; ++axis) {
    if (axis_column[0][axis] < 0) return std::nullopt;
  }
  int last = time_column;
  for (int g = 0; g < 3; ++g) {
    const bool all = axis_column[g][0] >= 0 && axis_column[g][1] >= 0 && axis_column[g][2] >= 0;
    for (int axis = 0; axis < 3; ++axis) {
      if (!all) axis_column[g][axis] = -1;  // a vector with one or two axes is not used
      last = std::max(last, axis_column[g][axis]);
    }
  }
  if (last >= static_cast<int>(ColumnLayout::kMaxColumns)) return std::nullopt;

  // The same layout the equivalent --columns would give, and the mapping to show.
  std::string spec, mapping;
  const char* const group_letter = "gam";
  for (int i = 0; i <= last; ++i) {
    std::string item = "_";
    if (i == time_column) {
      item = "t";
    } else {
      for (int g = 0; g < 3; ++g) {
        for (int axis = 0; axis < 3; ++axis) {
          if (axis_column[g][axis] == i) item = {group_letter[g], static_cast<char>('x' + axis)};
        }
      }
    }
    if (item != "_") {
      const ReadName& r = read[static_cast<std::size_t>(i)];
      if (!r.unit.empty()) item += ":" + std::string(r.unit);
      mapping += (mapping.empty() ? "" : ", ") + item.substr(0, item.find(':')) + "=" +
                 names[static_cast<std::size_t>(i)] + " [" +
                 (r.unit.empty() ? "SI, assumed: the name gives no unit" : std::string(r.unit)) +
                 "]";
    }
    spec += (spec.empty() ? "" : ",") + item;
  }
  return RecognisedLayout{parse_column_layout(spec), mapping};
}

}  // namespace imutrack
