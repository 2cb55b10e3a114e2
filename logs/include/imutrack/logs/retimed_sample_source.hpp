// A sample source whose rows are re-timed onto the regular clock fitted to their time column
// (regular_clock_fit.hpp): what replay reads a sample log through, `--time auto|as-given|regular`.
#pragma once

#include <memory>
#include <string>

#include "imutrack/logs/regular_clock_fit.hpp"
#include "imutrack/logs/sample_source.hpp"

namespace imutrack {

class RetimedSampleSource final : public SampleSource {
 public:
  RetimedSampleSource(std::unique_ptr<SampleSource> source, TimeBase base)
      : source_(std::move(source)), fit_(base) {}

  bool next(ImuSample& sample) override;
  std::string cut_last_row() const override { return source_->cut_last_row(); }
  std::string columns_note() const override { return source_->columns_note(); }
  std::optional<std::int64_t> utc_start_ns() const override { return source_->utc_start_ns(); }
  /// After the end: where the source's times came from, if it says (a bag's stamps), then what
  /// the fit found and did (describe()); empty when neither has anything to say.
  std::string time_note() const override {
    const std::string source = source_->time_note(), fit = describe(fit_.findings());
    return source.empty() || fit.empty() ? source + fit : source + "; " + fit;
  }

 private:
  std::unique_ptr<SampleSource> source_;
  RegularClockFit fit_;
};

}  // namespace imutrack
