#include "imutrack/logs/sample_log_writer.hpp"

#include <limits>

#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {
constexpr std::size_t kMaxLineBytes = 10 * 33;

char* append_vector(char* p, const std::optional<Eigen::Vector3d>& v) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 3; ++i) {
    *p++ = ',';
    p = append_shortest(p, v ? (*v)[i] : nan);
  }
  return p;
}
}  // namespace

SampleLogWriter::SampleLogWriter(std::string path, SampleLogLayout layout,
                                 const std::vector<std::pair<std::string, std::string>>& metadata)
    : SampleLogWriter(OutputFile(std::move(path), OutputMode::replace), layout, metadata) {}

SampleLogWriter::SampleLogWriter(OutputFile file, SampleLogLayout layout,
                                 const std::vector<std::pair<std::string, std::string>>& metadata)
    : out_(std::move(file)), layout_(layout) {
  for (const auto& [key, value] : metadata) {
    if (key.find_first_of(":\n\r") != std::string::npos ||
        value.find_first_of("\n\r") != std::string::npos) {
      throw IoError::in_file(out_.path(), "metadata key " + quote_field(key) +
                                              " or its value is not a single 'key: value' line");
    }
    out_.write_line("# " + key + ": " + value);
  }
  std::string header = "t_s,gx,gy,gz";
  if (layout_.accel) header += ",ax,ay,az";
  if (layout_.mag) header += ",mx,my,mz";
  out_.write_line(header);
}

void SampleLogWriter::write(const ImuSample& s) {
  char* p = out_.begin_line(kMaxLineBytes);
  p = append_shortest(p, s.t_s);
  p = append_vector(p, s.gyro_rad_s);
  if (layout_.accel) p = append_vector(p, s.accel_m_s2);
  if (layout_.mag) p = append_vector(p, s.mag_uT);
  out_.commit_line(p);
}

}  // namespace imutrack
