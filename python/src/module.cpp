// imutrack._core, the extension the package `imutrack` re-exports: the tracker, sample logs, the
// calibration fits and scored replays, with numpy arrays in and out. Units as everywhere in
// imutrack: SI (rad/s, m/s², µT, s), quaternions (w, x, y, z) body → world. A batch call runs its
// loop in C++ with the GIL released. Errors keep imutrack's messages: IoError (bad files) is
// imutrack.IoError, a subclass of OSError; std::invalid_argument (options that contradict the data,
// bad shapes) is ValueError.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "arrays.hpp"
#include "imutrack/bags/log_samples.hpp"
#include "imutrack/calibration/allan_report.hpp"
#include "imutrack/calibration/apply_calibration.hpp"
#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/calibration/gyro_bias_fit.hpp"
#include "imutrack/calibration/median.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "imutrack/replay/batch.hpp"
#include "imutrack/replay/replay.hpp"
#include "imutrack/tracker/forward_backward_smoother.hpp"
#include "imutrack/tracker/tracker.hpp"
#include "imutrack/tracker/tracker_param_table.hpp"
#include "imutrack/tracker/tracker_params_check.hpp"
#include "imutrack/version.hpp"

namespace imutrack::python {
namespace {

TrackingMode mode_from_name(const std::string& name) {
  for (const TrackingMode m :
       {TrackingMode::gyro, TrackingMode::six_d, TrackingMode::nine_d, TrackingMode::automatic}) {
    if (name == tracking_mode_name(m)) return m;
  }
  throw std::invalid_argument("mode: expected gyro, 6d, 9d or auto, got \"" + name + "\"");
}

// The whole stream through one tracker, or with offline through the forward-backward smoother:
// (N,4) q, (N,3) omega and bias, (N,) status, written into the arrays as each estimate is made.
// The live tracker reads each sample from the arrays as it is fed (no copy of the stream); the
// smoother keeps its own compact copy (SpooledSample, 72 bytes a sample, in memory).
py::dict track(const Array& t, const Array& gyro, const std::optional<Array>& accel,
               const std::optional<Array>& mag, const TrackerParams& params, bool offline) {
  const py::ssize_t n = check_stream(t, gyro, accel, mag);
  EstimateArrays out(n);
  const double* tp = t.data();
  const double* gp = gyro.data();
  const double* ap = accel ? accel->data() : nullptr;
  const double* mp = mag ? mag->data() : nullptr;
  const auto sample = [&](py::ssize_t k) {
    ImuSample s;
    s.t_s = tp[k];
    s.gyro_rad_s = Eigen::Map<const Eigen::Vector3d>(gp + 3 * k);
    if (ap) s.accel_m_s2 = Eigen::Map<const Eigen::Vector3d>(ap + 3 * k);
    if (mp) s.mag_uT = Eigen::Map<const Eigen::Vector3d>(mp + 3 * k);
    return s;
  };
  TrackingMode mode = params.mode;
  {
    py::gil_scoped_release unlocked;
    if (offline) {
      ForwardBackwardSmoother smoother(params);
      for (py::ssize_t k = 0; k < n; ++k) smoother.add(sample(k));
      smoother.run([&](const Estimate& e) { out.write(e); });
      mode = smoother.mode();
    } else {
      Tracker tracker(params);
      for (py::ssize_t k = 0; k < n; ++k) out.write(tracker.update(sample(k)));
      mode = tracker.mode();
    }
  }
  py::dict d = out.arrays();
  d["mode"] = tracking_mode_name(mode);
  return d;
}

// The --columns text as a layout (nullopt when empty); ValueError naming columns if bad.
std::optional<ColumnLayout> columns_layout(const std::string& columns) {
  if (columns.empty()) return std::nullopt;
  try {
    return parse_column_layout(columns);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("columns: ") + e.what());
  }
}

// What f returns, an OptionError of the topics a ValueError naming the keyword.
template <typename F>
auto with_keywords(F f) {
  try {
    return f();
  } catch (const OptionError& e) {
    throw py::value_error(e.spelled([](std::string_view field) {
      return field == "imu_topic" ? std::string("topic") : std::string(field);
    }));
  }
}

// ReplayOptions' fields as replay()'s keywords spell them (OptionError names the fields).
std::string replay_keyword(std::string_view field) {
  static const std::map<std::string_view, std::string_view> keywords{
      {"log_path", "log"},           {"output_path", "output"},
      {"svg_path", "svg"},           {"truth_path", "truth"},
      {"segments_path", "segments"}, {"truth_output_path", "truth_output"},
      {"tracker.mode", "mode"},      {"time_base", "time"},
      {"imu_topic", "topic"},        {"mag_topic", "mag_topic"},
  };
  const auto it = keywords.find(field);
  return std::string(it == keywords.end() ? field : it->second);
}

py::dict replay(const std::string& log, const std::string& truth, const std::string& segments,
                const std::string& mode, bool offline, const std::string& output,
                const std::string& calibration, const std::string& columns,
                const std::string& format, bool euler, double rate_hz, const std::string& svg,
                const std::string& truth_output, const std::string& time, bool estimates,
                const std::string& topic, const std::string& mag_topic, bool truth_from_message) {
  ReplayOptions o;
  o.log_path = log;
  o.topics = {topic, mag_topic};
  o.truth_from_message = truth_from_message;
  const std::optional<TimeBase> time_base = parse_time_base(time);
  if (!time_base)
    throw py::value_error("time: expected auto, as-given or regular, got \"" + time + "\"");
  o.time_base = *time_base;
  columns_layout(columns);  // a bad layout is a ValueError before anything is read
  o.columns = columns;
  if (format == "jsonl") {
    o.format = OrientationFormat::jsonl;
  } else if (format == "tum") {
    o.format = OrientationFormat::tum;
  } else if (format == "mcap") {
    o.format = OrientationFormat::mcap;
  } else if (format != "csv") {
    throw py::value_error("format: expected csv, jsonl, tum or mcap, got \"" + format + "\"");
  }
  o.euler = euler;
  o.rate_hz = rate_hz;
  o.svg_path = svg;
  o.truth_path = truth;
  o.segments_path = segments;
  o.truth_output_path = truth_output;
  o.output_path = output;
  o.offline = offline;
  o.tracker.mode = mode_from_name(mode);
  if (!calibration.empty()) apply_calibration(read_calibration_file(calibration), o.tracker);
  EstimateArrays kept;
  if (estimates) o.on_estimate = [&kept](const Estimate& e) { kept.write(e); };
  ReplayReport r;
  try {
    py::gil_scoped_release unlocked;
    r = run_replay(o);
  } catch (const OptionError& e) {
    throw py::value_error(e.spelled(replay_keyword));
  }
  if (const std::string why = why_nothing_integrated(o, r); !why.empty()) {
    throw IoError::in_file(log, "nothing integrated: " + why);
  }
  py::dict d;
  d["samples"] = r.counters.samples;
  d["integrated"] = r.counters.integrated;
  if (!r.columns_note.empty()) d["columns_read_as"] = r.columns_note;
  if (!r.time_note.empty()) d["time_column"] = r.time_note;
  d["mode"] = tracking_mode_name(r.mode);
  d["gyro_bias"] = vector3(r.gyro_bias_rad_s);
  d["final_orientation"] = quaternion_wxyz(r.final_orientation);
  if (r.score) {
    d["total_deg"] = r.score->rms.total_deg();
    d["heading_deg"] = r.score->rms.heading_deg();
    d["inclination_deg"] = r.score->rms.inclination_deg();
    d["scored_rows"] = r.score->rms.count();
    d["at_rest_rows"] = r.score->at_rest_rows;
    d["accel_rejected_rows"] = r.score->accel_rejected_rows;
    d["mag_rejected_rows"] = r.score->mag_rejected_rows;
  }
  if (estimates) {
    for (const auto& [key, value] : kept.arrays()) d[key] = value;
  }
  return d;
}

// A setter that refuses what the tracker cannot use, by the same check as the command line's
// (tracker_params_check.hpp): ValueError naming the field.
template <typename Params, typename Value>
auto checked_setter(Value Params::*field) {
  return [field](Params& p, const Value& v) {
    Params changed = p;
    changed.*field = v;
    validate(changed);
    p = changed;
  };
}

// A property for each number of the parameter table (tracker_param_table.hpp) on `cls`, the
// table's help as its docstring, refused out of its range by name.
template <typename Params, typename Class>
void bind_numbers(Class& cls, bool drift) {
  for (const TrackerParam& entry : kTrackerParams) {
    if (entry.kind != ParamKind::number || entry.is_drift() != drift) continue;
    const std::string doc = std::string(entry.help) + (*entry.unit ? ", " : "") + entry.unit +
                            "; " + entry.range_text() + ", default " + entry.default_value_text();
    cls.def_property(
        std::string(entry.field_name()).c_str(),
        [&entry](const Params& p) {
          if constexpr (std::is_same_v<Params, TrackerParams>)
            return entry.value_in(p);
          else
            return p.*entry.drift_number;
        },
        [&entry](Params& p, double v) {
          if (const std::string why = entry.why_not(v); !why.empty())
            throw std::invalid_argument(why);
          if constexpr (std::is_same_v<Params, TrackerParams>)
            entry.value_in(p) = v;
          else
            p.*entry.drift_number = v;
        },
        doc.c_str());
  }
}

// A vector or matrix property, checked by validate() as a whole.
template <typename Value>
void bind_checked(py::class_<TrackerParams>& cls, const char* name, Value TrackerParams::*field) {
  cls.def_property(
      name, [field](const TrackerParams& p) { return p.*field; }, checked_setter(field),
      find_tracker_param(name)->help);
}

py::dict parameter_entry(const TrackerParam& p) {
  py::dict d;
  d["name"] = p.name;
  d["unit"] = p.unit;
  d["help"] = p.help;
  if (p.kind == ParamKind::number) {
    d["default"] = p.value_in(TrackerParams{});
    d["min"] = p.min;
    d["max"] = p.max;
    d["above_min"] = p.above_min;
    d["infinity_allowed"] = p.infinity_allowed;
  } else {
    d["default"] = p.default_text;
  }
  return d;
}

void bind_params(py::module_& m) {
  py::class_<DriftCorrectionParams> drift(
      m, "DriftCorrectionParams",
      "The 6D/9D correction's parameters (imutrack.parameters() "
      "lists their units, ranges and defaults)");
  drift.def(py::init<>());
  bind_numbers<DriftCorrectionParams>(drift, true);
  drift.def_readwrite("estimate_bias", &DriftCorrectionParams::estimate_bias,
                      find_tracker_param("drift.estimate_bias")->help);
  py::class_<TrackerParams> params(m, "TrackerParams",
                                   "The tracker's parameters (imutrack.parameters() lists them)");
  params.def(py::init<>())
      .def_property(
          "mode", [](const TrackerParams& p) { return std::string(tracking_mode_name(p.mode)); },
          [](TrackerParams& p, const std::string& name) { p.mode = mode_from_name(name); },
          find_tracker_param("mode")->help)
      .def_property(
          "integrator",
          [](const TrackerParams& p) {
            return std::string(p.integrator == IntegratorOrder::second ? "second" : "first");
          },
          [](TrackerParams& p, const std::string& name) {
            if (name != "first" && name != "second")
              throw std::invalid_argument("integrator: expected first or second, got \"" + name +
                                          "\"");
            p.integrator = name == "second" ? IntegratorOrder::second : IntegratorOrder::first;
          },
          find_tracker_param("integrator")->help)
      .def_property(
          "drift", [](TrackerParams& p) -> DriftCorrectionParams& { return p.drift; },
          checked_setter(&TrackerParams::drift), py::return_value_policy::reference_internal);
  bind_numbers<TrackerParams>(params, false);
  bind_checked(params, "gyro_bias_rad_s", &TrackerParams::gyro_bias_rad_s);
  bind_checked(params, "gyro_matrix", &TrackerParams::gyro_matrix);
  bind_checked(params, "accel_bias", &TrackerParams::accel_bias);
  bind_checked(params, "accel_matrix", &TrackerParams::accel_matrix);
  bind_checked(params, "mag_bias", &TrackerParams::mag_bias);
  bind_checked(params, "mag_matrix", &TrackerParams::mag_matrix);
  params.def_property(
      "initial_orientation",
      [](const TrackerParams& p) -> py::object {
        if (!p.initial_orientation) return py::none();
        return quaternion_wxyz(*p.initial_orientation);
      },
      [](TrackerParams& p, const std::optional<Array>& q) {
        TrackerParams changed = p;
        if (!q) {
          changed.initial_orientation.reset();
        } else if (q->ndim() != 1 || q->shape(0) != 4) {
          throw std::invalid_argument("initial_orientation: expected w, x, y, z");
        } else {
          changed.initial_orientation = Eigen::Quaterniond(q->at(0), q->at(1), q->at(2), q->at(3));
        }
        validate(changed);
        p = changed;
      },
      find_tracker_param("initial_orientation")->help);
  m.def(
      "parameters",
      [] {
        py::list list;
        for (const TrackerParam& p : kTrackerParams) list.append(parameter_entry(p));
        return list;
      },
      "The parameter table: each parameter's name (drift numbers as drift.NAME), unit, default, "
      "range and help");
}

void bind_tracker(py::module_& m) {
  py::class_<Estimate>(m, "Estimate", "One sample's estimate (estimate.hpp)")
      .def_readonly("t_s", &Estimate::t_s)
      .def_property_readonly("q", [](const Estimate& e) { return quaternion_wxyz(e.q); })
      .def_property_readonly("omega_rad_s",
                             [](const Estimate& e) { return vector3(e.omega_rad_s); })
      .def_property_readonly("bias_rad_s", [](const Estimate& e) { return vector3(e.bias_rad_s); })
      .def_readonly("bias_sigma_rad_s", &Estimate::bias_sigma_rad_s)
      .def_readonly("inclination_error_deg", &Estimate::inclination_error_deg)
      .def_readonly("heading_error_deg", &Estimate::heading_error_deg)
      .def_readonly("gyro_scale_error", &Estimate::gyro_scale_error)
      .def_readonly("status", &Estimate::status)
      .def_readonly("sequence", &Estimate::sequence);
  py::class_<TrackerState>(m, "TrackerState",
                           "What a tracker learned and did (tracker_state.hpp): from "
                           "Tracker.state(), for Tracker.set_state()")
      .def_property_readonly("mode",
                             [](const TrackerState& s) { return tracking_mode_name(s.mode); })
      .def_readonly("started", &TrackerState::started)
      .def_property_readonly("gyro_bias_rad_s",
                             [](const TrackerState& s) { return vector3(s.gyro_bias_rad_s); })
      .def_property_readonly("bias_seed_rad_s",
                             [](const TrackerState& s) { return vector3(s.bias_seed_rad_s); })
      .def_property_readonly(
          "bias_sigma_rad_s",
          [](const TrackerState& s) { return std::sqrt(s.correction.bias.variance); })
      .def_property_readonly(
          "gyro_noise_rad_s",
          [](const TrackerState& s) { return std::sqrt(s.correction.rest.gyro_noise_variance); })
      .def_property_readonly("gyro_scale_error",
                             [](const TrackerState& s) { return s.correction.heading.scale_error; })
      .def_property_readonly("at_rest",
                             [](const TrackerState& s) { return s.correction.rest.at_rest; })
      .def_property_readonly("q",
                             [](const TrackerState& s) { return quaternion_wxyz(s.integrator.q); })
      .def_property_readonly("samples", [](const TrackerState& s) { return s.counters.samples; });
  py::class_<Tracker>(m, "Tracker", "The tracker, one sample at a time (see also track())")
      .def(py::init<const TrackerParams&>(), py::arg("params") = TrackerParams{})
      .def(
          "update",
          [](Tracker& t, double t_s, const Array& gyro, const std::optional<Array>& accel,
             const std::optional<Array>& mag) {
            ImuSample s;
            s.t_s = t_s;
            s.gyro_rad_s = to_vector3(gyro, "gyro");
            if (accel) s.accel_m_s2 = to_vector3(*accel, "accel");
            if (mag) s.mag_uT = to_vector3(*mag, "mag");
            return t.update(s);
          },
          py::arg("t_s"), py::arg("gyro"), py::arg("accel") = py::none(),
          py::arg("mag") = py::none())
      .def("state", &Tracker::state,
           "A copy of what the tracker learned and did; set_state() continues from it exactly")
      .def("set_state", &Tracker::set_state, py::arg("state"),
           "Continues from a state() of a tracker with the same parameters")
      .def("reset", &Tracker::reset, "Forgets everything since the tracker was made")
      .def_property_readonly(
          "params", [](const Tracker& t) { return t.params(); },
          "A copy of the parameters the tracker was made with (it never changes them)")
      .def_property_readonly("estimate", &Tracker::estimate)
      .def_property_readonly("mode", [](const Tracker& t) { return tracking_mode_name(t.mode()); });
  m.def("track", &track, py::arg("t"), py::arg("gyro"), py::arg("accel") = py::none(),
        py::arg("mag") = py::none(), py::arg("params") = TrackerParams{},
        py::arg("offline") = false,
        "Tracks a whole stream: t (N,) s, gyro (N,3) rad/s, accel (N,3) m/s², mag (N,3) µT. "
        "Returns q (N,4) w,x,y,z, omega (N,3), bias (N,3), status (N,) and the mode used. "
        "offline: smoothed forward and backward over the whole stream, as replay's --offline.");
}

// Times a sample log must have to be read back: finite and increasing (SampleLogReader's rule).
void refuse_unreadable_times(const std::vector<ImuSample>& samples) {
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (!std::isfinite(samples[k].t_s)) {
      throw py::value_error("t: row " + std::to_string(k) + " is not finite");
    }
    if (k > 0 && !(samples[k].t_s > samples[k - 1].t_s)) {
      throw py::value_error("t: row " + std::to_string(k) +
                            " is not after the previous one: "
                            "times must increase");
    }
  }
}

void bind_logs_and_calibration(py::module_& m) {
  m.def(
      "read_sample_log",
      [](const std::string& path, const std::string& columns, const std::string& topic,
         const std::string& mag_topic) {
        const std::optional<ColumnLayout> layout = columns_layout(columns);
        const SampleLog log = with_keywords([&] {
          return bags::load_log_samples(path, {layout ? &*layout : nullptr,
                                               TimeColumnOrder::Rule::strictly_increasing,
                                               {topic, mag_topic}});
        });
        // The command line's warning of a cut last row, or of a file cut off, as Python's.
        if (!log.cut_last_row.empty() &&
            PyErr_WarnEx(PyExc_UserWarning, log.cut_last_row.c_str(), 1) != 0) {
          throw py::error_already_set();
        }
        return arrays_from_samples(log.samples);
      },
      py::arg("path"), py::arg("columns") = "", py::arg("topic") = "", py::arg("mag_topic") = "",
      "A sample log (plain or .gz), ROS 1 bag or MCAP file as arrays: t, gyro[, accel][, mag]; "
      "columns as `--columns` for a CSV in another program's layout (t:ms,gx:dps,...), else read "
      "by name; topic and mag_topic as `--topic` and `--mag-topic` for a bag or MCAP file. A "
      "last row cut short, or a bag or MCAP file cut off before its writer closed it, is read up "
      "to there with a UserWarning that says where");
  m.def(
      "write_sample_log",
      [](const std::string& path, const Array& t, const Array& gyro,
         const std::optional<Array>& accel, const std::optional<Array>& mag) {
        const auto samples = samples_from_arrays(t, gyro, accel, mag);
        refuse_unreadable_times(samples);
        SampleLogWriter w(path, SampleLogLayout{accel.has_value(), mag.has_value()});
        for (const ImuSample& s : samples) w.write(s);
        w.close();
      },
      py::arg("path"), py::arg("t"), py::arg("gyro"), py::arg("accel") = py::none(),
      py::arg("mag") = py::none(), "Writes a sample log (complete, or not at all)");
  m.def(
      "fit_gyro_bias",
      [](const Array& t, const Array& gyro, std::optional<double> tau0) {
        const auto samples = samples_from_arrays(t, gyro, {}, {});
        refuse_unreadable_times(samples);
        for (std::size_t k = 0; k < samples.size(); ++k) {
          if (!samples[k].gyro_rad_s.allFinite()) {
            throw py::value_error("gyro: row " + std::to_string(k) + " is not finite");
          }
        }
        const double tau0_s = tau0 ? *tau0 : median_interval_s(samples);
        if (!(tau0_s > 0) || !std::isfinite(tau0_s)) {
          throw py::value_error("tau0_s: expected the sample period, s, above 0");
        }
        const GyroBiasFit f = fit_gyro_bias(samples, tau0_s);
        py::dict d;
        d["bias_rad_s"] = vector3(f.bias_rad_s);
        d["standard_error_rad_s"] = vector3(f.standard_error_rad_s);
        d["noise_density_rad_s_sqrt_hz"] = vector3(f.noise_density_rad_s_sqrt_hz);
        d["samples"] = f.samples;
        d["warnings"] = f.warnings;
        return d;
      },
      py::arg("t"), py::arg("gyro"), py::arg("tau0_s") = py::none(),
      "The gyro bias from samples at rest (robust Ceres fit), as `imutrack calibrate bias`. "
      "tau0_s: the sample period, s, which the noise density is computed with (default: the "
      "median interval of t, as the command measures it; not the fit's 0.1 s window)");
  m.def(
      "allan",
      [](const std::string& path, const std::string& columns, const std::string& topic,
         const std::string& mag_topic) {
        const std::optional<ColumnLayout> layout = columns_layout(columns);
        const auto samples = with_keywords([&] {
          return bags::open_log_samples(path, {layout ? &*layout : nullptr,
                                               TimeColumnOrder::Rule::strictly_increasing,
                                               {topic, mag_topic}});
        });
        const RestLogAllan a = allan_of_rest_samples(*samples, path);
        py::dict d;
        d["tau0_s"] = a.tau0_s;
        for (const AllanAxis& x : a.axes) {
          py::dict axis;
          axis["tau_s"] = x.curve.tau_s;
          axis["adev"] = x.curve.adev;
          axis["N"] = x.noise.angle_random_walk;
          axis["B"] = x.noise.bias_instability;
          axis["K"] = x.noise.rate_random_walk;
          d[x.name.c_str()] = axis;
        }
        return d;
      },
      py::arg("path"), py::arg("columns") = "", py::arg("topic") = "", py::arg("mag_topic") = "",
      "Allan deviation and N, B, K of every axis of a log at rest");
  m.def("replay", &replay, py::arg("log"), py::arg("truth") = "", py::arg("segments") = "",
        py::arg("mode") = "auto", py::arg("offline") = false, py::arg("output") = "",
        py::arg("calibration") = "", py::arg("columns") = "", py::arg("format") = "csv",
        py::arg("euler") = false, py::arg("rate_hz") = 0.0, py::arg("svg") = "",
        py::arg("truth_output") = "", py::arg("time") = "auto", py::arg("estimates") = true,
        py::arg("topic") = "", py::arg("mag_topic") = "", py::arg("truth_from_message") = false,
        "`imutrack replay` from Python: the same pipeline and scores (total_deg, heading_deg, "
        "inclination_deg when a truth log is given); truth_output is --truth-output, time is "
        "--time (time_column says what a re-timing found). With estimates (the default), every "
        "sample's estimate as arrays too: t (N,), q (N,4) w,x,y,z, omega and bias (N,3), "
        "status (N,)");
}

// The table `replay --batch` makes, of figures a replay anywhere gave (dicts with BatchLogFigures'
// fields; imutrack.batch gathers them from its workers).
BatchLogFigures figures_from(const py::dict& d) {
  BatchLogFigures f;
  f.name = d["name"].cast<std::string>();
  f.error = d.contains("error") ? d["error"].cast<std::string>() : "";
  if (!f.error.empty()) return f;
  f.samples = d["samples"].cast<std::uint64_t>();
  f.mode = mode_from_name(d["mode"].cast<std::string>());
  if (d.contains("scored_rows")) {
    f.scored_rows = d["scored_rows"].cast<std::uint64_t>();
    f.total_deg = d["total_deg"].cast<double>();
    f.heading_deg = d["heading_deg"].cast<double>();
    f.inclination_deg = d["inclination_deg"].cast<double>();
    f.at_rest_rows = d["at_rest_rows"].cast<std::uint64_t>();
    f.accel_rejected_rows = d["accel_rejected_rows"].cast<std::uint64_t>();
    f.mag_rejected_rows = d["mag_rejected_rows"].cast<std::uint64_t>();
  }
  return f;
}

void bind_batch(py::module_& m) {
  m.def(
      "find_batch_logs",
      [](const std::vector<std::string>& paths) {
        py::list logs;
        try {
          for (const BatchEntry& e : find_batch_entries(paths)) {
            py::dict d;
            d["name"] = e.name;
            d["log"] = e.log_path;
            d["truth"] = e.truth_path;
            d["segments"] = e.segments_path;
            logs.append(d);
          }
        } catch (const OptionError& e) {
          throw py::value_error(e.spelled([](std::string_view) { return std::string("paths"); }));
        }
        return logs;
      },
      py::arg("paths"),
      "The logs `replay --batch` would replay: each NAME.csv[.gz] of these folders (or these "
      "logs) with NAME_truth.csv[.gz] beside it, sorted by name, as dicts of name, log, truth "
      "and segments (\"\" when there is no NAME_movement_segments.csv)");
  m.def(
      "batch_table",
      [](const py::list& figures, const std::string& format) {
        std::vector<BatchLogFigures> logs;
        for (const py::handle& f : figures) logs.push_back(figures_from(f.cast<py::dict>()));
        if (format == "csv") return batch_table_csv(logs);
        if (format == "markdown") return batch_table_markdown(logs);
        throw py::value_error("format: expected csv or markdown, got \"" + format + "\"");
      },
      py::arg("figures"), py::arg("format") = "csv",
      "The table of `replay --batch` (csv: as --table writes it; markdown: as it prints it) of "
      "one dict per log: name, and error, or samples, mode and (when scored) scored_rows, "
      "total_deg, heading_deg, inclination_deg, at_rest_rows, accel_rejected_rows, "
      "mag_rejected_rows, as replay() returns them");
}

}  // namespace
}  // namespace imutrack::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "imutrack: IMU orientation tracking on S³";
  m.attr("__version__") = imutrack::kVersion;
  py::register_exception<imutrack::IoError>(m, "IoError", PyExc_OSError);
  imutrack::python::bind_params(m);
  imutrack::python::bind_tracker(m);
  imutrack::python::bind_logs_and_calibration(m);
  imutrack::python::bind_batch(m);
}
