// What a fit throws when the data cannot determine what it fits: readings that do not change,
// all zero or not finite, a solver that did not converge. The message says what is missing, in
// the data's terms ("turn the sensor through many directions"); nothing should be written.
#pragma once

#include <stdexcept>

namespace imutrack {

struct FitRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace imutrack
