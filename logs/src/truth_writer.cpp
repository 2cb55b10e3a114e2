#include "imutrack/logs/truth_writer.hpp"

#include <stdexcept>

#include <utility>

#include "imutrack/logs/csv_numbers.hpp"
#include "tum_line.hpp"

namespace imutrack {

namespace {
constexpr int kDecimals = 9;                        // as the orientation output: 1 ns, 2e-9
constexpr std::size_t kMaxLineBytes = 8 * 34 + 32;  // 8 numbers and jsonl's names
}  // namespace

TruthWriter::TruthWriter(std::string path, OrientationFormat format)
    : out_(std::move(path)), format_(format) {
  if (format_ == OrientationFormat::mcap) {
    throw std::invalid_argument("TruthWriter writes lines: csv, jsonl or tum");
  }
  if (format_ == OrientationFormat::csv) out_.write_line(kCsvHeader);
  if (format_ == OrientationFormat::tum) out_.write_line(tum::kHeader);
}

void TruthWriter::write(double t_s, const Eigen::Quaterniond& q) {
  char* p = out_.begin_line(kMaxLineBytes);
  switch (format_) {
    case OrientationFormat::csv:
      p = append_fixed(p, t_s, kDecimals);
      for (const double x : {q.w(), q.x(), q.y(), q.z()}) {
        *p++ = ',';
        p = append_fixed(p, x, kDecimals);
      }
      break;
    case OrientationFormat::jsonl:
      p = append_text(p, "{\"t_s\":");
      p = append_fixed(p, t_s, kDecimals);
      p = append_text(p, ",\"q\":[");
      for (const double x : {q.w(), q.x(), q.y(), q.z()}) {
        p = append_fixed(p, x, kDecimals);
        *p++ = ',';
      }
      p = append_text(p - 1, "]}");
      break;
    case OrientationFormat::tum:
    case OrientationFormat::mcap:  // refused by the constructor
      p = tum::append_line(p, t_s, q);
      break;
  }
  out_.commit_line(p);
}

}  // namespace imutrack
