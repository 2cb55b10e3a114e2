// numpy arrays to and from imutrack's samples and estimates, checked with errors that name the
// argument and the shape expected.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "imutrack/tracker/estimate.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// N, after checking that t is (N,) and gyro, accel and mag (when given) are (N,3). Throws
/// std::invalid_argument (ValueError) naming the argument on a wrong shape.
py::ssize_t check_stream(const Array& t, const Array& gyro, const std::optional<Array>& accel,
                         const std::optional<Array>& mag);

/// Samples from t (N,) and gyro (N,3), with accel and mag (N,3) when given (None: absent).
/// Throws std::invalid_argument (ValueError) naming the argument on a wrong shape.
std::vector<ImuSample> samples_from_arrays(const Array& t, const Array& gyro,
                                           const std::optional<Array>& accel,
                                           const std::optional<Array>& mag);

/// A dict of arrays: t (N,), gyro (N,3), and accel, mag (N,3) when the samples have them.
py::dict arrays_from_samples(const std::vector<ImuSample>& samples);

/// (3,) array of v, (4,) array w, x, y, z of q.
py::array_t<double> vector3(const Eigen::Vector3d& v);
py::array_t<double> quaternion_wxyz(const Eigen::Quaterniond& q);
Eigen::Vector3d to_vector3(const Array& a, const char* name);

}  // namespace imutrack::python
