#include "imutrack/logs/sample_log_reader.hpp"

#include "imutrack/logs/utc_time.hpp"

#include <algorithm>

namespace imutrack {

SampleLogReader::SampleLogReader(std::string path, const ColumnLayout* columns,
                                 TimeColumnOrder::Rule time_order)
    : table_(std::move(path), kExpected), time_order_(time_order) {
  for (const auto& [key, value] : table_.metadata()) {
    if (key == "mag_unit") mag_unit_ = value;
    if (key == "start") utc_start_ns_ = parse_utc_iso8601_ns(value);
  }
  if (columns) {
    if (!columns->has_time) {
      throw IoError::at_line(table_.path(), table_.header_line(),
                             "--columns has no t: a sample log needs its time column");
    }
    if (columns->count > table_.columns().size()) {
      throw IoError::at_line(table_.path(), table_.header_line(),
                             "--columns names " + std::to_string(columns->count) +
                                 " columns, the header has " +
                                 std::to_string(table_.columns().size()));
    }
    use_layout(*columns);
  } else if (const auto recognised = table_.find_column("t_s")
                                         ? std::nullopt
                                         : recognise_column_names(table_.columns())) {
    use_layout(recognised->layout);
    columns_note_ = recognised->mapping;
  } else {
    t_ = table_.require_column("t_s");
    gyro_ = {table_.require_column("gx"), table_.require_column("gy"), table_.require_column("gz")};
    accel_ = optional_triplet("ax", "ay", "az");
    mag_ = optional_triplet("mx", "my", "mz");
  }
  std::vector<std::size_t> used = {t_, gyro_[0], gyro_[1], gyro_[2]};
  for (const auto& v : {accel_, mag_}) {
    if (v[0] != kAbsent) used.insert(used.end(), v.begin(), v.end());
  }
  table_.parse_only(used);
  row_.assign(*std::max_element(used.begin(), used.end()) + 1, 0.0);
}

void SampleLogReader::use_layout(const ColumnLayout& layout) {
  for (std::size_t i = 0; i < layout.count; ++i) {
    const LayoutColumn& c = layout.columns[i];
    switch (c.target) {
      case LayoutColumn::time:
        t_ = i;
        t_to_s_ = c.to_si;
        break;
      case LayoutColumn::gyro:
        gyro_[c.axis] = i;
        gyro_to_si_[c.axis] = c.to_si;
        break;
      case LayoutColumn::accel:
        accel_[c.axis] = i;
        accel_to_si_[c.axis] = c.to_si;
        break;
      case LayoutColumn::mag:
        mag_[c.axis] = i;
        mag_to_si_[c.axis] = c.to_si;
        break;
      case LayoutColumn::skip:
        break;
    }
  }
  if (layout.has_mag) mag_unit_ = layout.mag_unit;
}

std::array<std::size_t, 3> SampleLogReader::optional_triplet(const char* x, const char* y,
                                                             const char* z) const {
  const auto ix = table_.find_column(x), iy = table_.find_column(y), iz = table_.find_column(z);
  if (!ix && !iy && !iz) return {kAbsent, kAbsent, kAbsent};
  // A vector with one or two of its axes is a mistake, not an absent sensor.
  table_.require_column(x);
  table_.require_column(y);
  table_.require_column(z);
  return {*ix, *iy, *iz};
}

bool SampleLogReader::next(ImuSample& sample) {
  if (!table_.next_row(row_)) return false;
  const double t_s = row_[t_] * t_to_s_;
  time_order_.check(table_, t_, t_s);
  sample.t_s = t_s;
  sample.time_source = TimeSource::device;
  const auto vector = [&](const std::array<std::size_t, 3>& at,
                          const std::array<double, 3>& to_si) {
    return Eigen::Vector3d(row_[at[0]] * to_si[0], row_[at[1]] * to_si[1], row_[at[2]] * to_si[2]);
  };
  sample.gyro_rad_s = vector(gyro_, gyro_to_si_);
  if (has_accel()) {
    sample.accel_m_s2 = vector(accel_, accel_to_si_);
  } else {
    sample.accel_m_s2.reset();
  }
  if (has_mag()) {
    sample.mag_uT = vector(mag_, mag_to_si_);
  } else {
    sample.mag_uT.reset();
  }
  return true;
}

SampleLog load_sample_log(const std::string& path, const ColumnLayout* columns) {
  SampleLog log;
  SampleLogReader reader(path, columns);
  log.columns_note = reader.columns_note();
  log.has_accel = reader.has_accel();
  log.has_mag = reader.has_mag();
  for (ImuSample s; reader.next(s);) log.samples.push_back(s);
  log.cut_last_row = reader.cut_last_row();
  return log;
}

std::vector<ImuSample> read_sample_log(const std::string& path, std::string* cut_row) {
  SampleLog log = load_sample_log(path, nullptr);
  if (cut_row) *cut_row = std::move(log.cut_last_row);
  return std::move(log.samples);
}

}  // namespace imutrack
