#include "imutrack/logs/retimed_sample_source.hpp"

namespace imutrack {

bool RetimedSampleSource::next(ImuSample& sample) {
  while (!fit_.pop(sample)) {
    if (fit_.finished()) return false;
    ImuSample read;
    if (source_->next(read)) {
      fit_.push(read);
    } else {
      fit_.finish();
    }
  }
  return true;
}

}  // namespace imutrack
