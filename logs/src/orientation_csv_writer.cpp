#include "imutrack/logs/orientation_csv_writer.hpp"

#include <charconv>

#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack {

namespace {
constexpr int kDecimals = 9;
constexpr std::size_t kMaxLineBytes = 12 * 34;  // 12 fields of at most 32 bytes and a comma
}  // namespace

OrientationCsvWriter::OrientationCsvWriter(std::string path) : out_(std::move(path)) {
  out_.write_line(kHeader);
}

void OrientationCsvWriter::write(const Estimate& e) {
  char* p = out_.begin_line(kMaxLineBytes);
  const auto field = [&p](double x) {
    p = append_fixed(p, x, kDecimals);
    *p++ = ',';
  };
  field(e.t_s);
  field(e.q.w());
  field(e.q.x());
  field(e.q.y());
  field(e.q.z());
  for (int i = 0; i < 3; ++i) field(e.omega_rad_s[i]);
  for (int i = 0; i < 3; ++i) field(e.bias_rad_s[i]);
  p = std::to_chars(p, p + 16, e.status).ptr;
  out_.commit_line(p);
}

}  // namespace imutrack
