#include "imutrack/logs/sample_log_reader.hpp"

namespace imutrack {

SampleLogReader::SampleLogReader(std::string path)
    : table_(std::move(path), kExpected),
      t_(table_.require_column("t_s")),
      gyro_{table_.require_column("gx"), table_.require_column("gy"), table_.require_column("gz")},
      accel_(optional_triplet("ax", "ay", "az")),
      mag_(optional_triplet("mx", "my", "mz")),
      row_(table_.columns().size()) {}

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
  time_order_.check(table_, t_, row_[t_]);
  sample.t_s = row_[t_];
  sample.time_source = TimeSource::device;
  sample.gyro_rad_s = {row_[gyro_[0]], row_[gyro_[1]], row_[gyro_[2]]};
  if (has_accel()) {
    sample.accel_m_s2 = Eigen::Vector3d(row_[accel_[0]], row_[accel_[1]], row_[accel_[2]]);
  } else {
    sample.accel_m_s2.reset();
  }
  if (has_mag()) {
    sample.mag_uT = Eigen::Vector3d(row_[mag_[0]], row_[mag_[1]], row_[mag_[2]]);
  } else {
    sample.mag_uT.reset();
  }
  return true;
}

std::vector<ImuSample> read_sample_log(const std::string& path, std::string* cut_row) {
  std::vector<ImuSample> samples;
  SampleLogReader reader(path);
  for (ImuSample s; reader.next(s);) samples.push_back(s);
  if (cut_row) *cut_row = reader.cut_last_row();
  return samples;
}

}  // namespace imutrack
