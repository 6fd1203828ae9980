// python/funcvol_module.cpp: the `funcvol` Python module (pybind11, numpy in and out). Opens
// .fvol files and evaluates them at points, on grids, at steps or at any time between; encodes
// numpy series into .fvol files with the CLI's options and messages; verifies a file against
// data. Long work runs without the GIL. Errors: bad arguments raise ValueError, files OSError,
// with the CLI's one-line messages. Knows no more than the apps do: it calls the library.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "funcvol/codec/continuous_time.h"
#include "funcvol/codec/encode_request.h"
#include "funcvol/codec/encoder.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/core/size_limits.h"
#include "funcvol/io/container.h"
#include "funcvol/io/file_report.h"

namespace py = pybind11;
using namespace funcvol;

namespace {

using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Values = py::array_t<float, py::array::c_style | py::array::forcecast>;

// An (N, 3) array as float64 world points (the library's positions).
std::vector<Vec3> points_of(const Points& points, const char* what) {
  if (points.ndim() != 2 || points.shape(1) != 3) {
    std::string shape;
    for (py::ssize_t d = 0; d < points.ndim(); ++d) {
      if (d > 0) shape += ", ";
      shape += std::to_string(points.shape(d));
    }
    throw py::value_error(std::string(what) + " must be an (N, 3) array, not shape (" + shape +
                          ")");
  }
  const auto p = points.unchecked<2>();
  std::vector<Vec3> out(std::size_t(p.shape(0)));
  for (py::ssize_t i = 0; i < p.shape(0); ++i) {
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(p(i, a)))
        throw py::value_error(std::string(what) + ": point " + std::to_string(i) +
                              " is not finite");
    out[std::size_t(i)] = {p(i, 0), p(i, 1), p(i, 2)};
  }
  return out;
}

py::array_t<double> to_numpy(std::vector<double> v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>({py::ssize_t(owned->size())}, {py::ssize_t(sizeof(double))},
                             owned->data(), free_when_done);
}

class PySequence {
 public:
  explicit PySequence(Sequence s, std::string path) : seq_(std::move(s)), path_(std::move(path)) {}
  std::size_t size() const { return seq_.size(); }
  const Sequence& sequence() const { return seq_; }

  py::array_t<double> times() const {
    std::vector<double> t;
    for (const Frame& f : seq_.frames) t.push_back(f.time);
    return to_numpy(std::move(t));
  }

  // `funcvol info --json` of the file, read on first use (io/file_report.h).
  py::dict info() const {
    if (!info_) info_ = to_json(report_file(path_)).dump();
    return py::module_::import("json").attr("loads")(*info_);  // a fresh dict: callers may edit it
  }

  py::list frames() const { return py::list(info()["frames"]); }

  std::vector<double> eval(const std::vector<Vec3>& points, std::optional<std::size_t> step,
                           std::optional<double> time) const {
    if (step.has_value() == time.has_value())
      throw py::value_error("eval: give step= or time= (one of them)");
    check_step_or_time(step, time);
    py::gil_scoped_release release;
    return step ? seq_.evaluate(*step, points) : evaluate_at_time(seq_, *time, points);
  }

  // The grid eval_grid evaluates on: the input's grid, or dims (default 64³) over the data's
  // bounds; origin and spacing replace the ones derived. One source for eval_grid and grid().
  Grid grid_for(std::optional<std::array<int, 3>> dims, std::optional<std::array<double, 3>> origin,
                std::optional<std::array<double, 3>> spacing) const {
    Grid g;
    if (!seq_.info.grids.empty()) g = seq_.info.grids.front();
    if (dims || seq_.info.grids.empty()) {
      const std::array<int, 3> n = dims.value_or(std::array<int, 3>{64, 64, 64});
      for (int a = 0; a < 3; ++a) {
        if (n[a] < 1 || n[a] > 4096)
          throw py::value_error("eval_grid: dims must be 1..4096 per axis");
        const double lo = seq_.info.world_bounds.lo[a], hi = seq_.info.world_bounds.hi[a];
        g.dims[a] = n[a];
        g.origin[a] = lo;
        g.spacing[a] = n[a] > 1 ? (hi - lo) / (n[a] - 1) : 1;
      }
    }
    if (origin) {
      for (int a = 0; a < 3; ++a)
        if (!std::isfinite((*origin)[a])) throw py::value_error("eval_grid: origin must be finite");
      g.origin = Vec3{(*origin)[0], (*origin)[1], (*origin)[2]};
    }
    if (spacing) {
      for (int a = 0; a < 3; ++a)
        if (!((*spacing)[a] > 0) || !std::isfinite((*spacing)[a]))
          throw py::value_error("eval_grid: spacing must be finite and > 0");
      g.spacing = Vec3{(*spacing)[0], (*spacing)[1], (*spacing)[2]};
    }
    return g;
  }

  py::dict grid(std::optional<std::array<int, 3>> dims) const {
    const Grid g = grid_for(dims, std::nullopt, std::nullopt);
    py::dict d;
    d["dims"] = py::make_tuple(g.dims[0], g.dims[1], g.dims[2]);
    d["origin"] = py::make_tuple(g.origin.x, g.origin.y, g.origin.z);
    d["spacing"] = py::make_tuple(g.spacing.x, g.spacing.y, g.spacing.z);
    return d;
  }

  // (nz, ny, nx) values on a grid at a step, or at a time between steps (continuous time).
  py::array_t<double> eval_grid(std::optional<std::size_t> step,
                                std::optional<std::array<int, 3>> dims,
                                std::optional<std::array<double, 3>> origin,
                                std::optional<std::array<double, 3>> spacing,
                                std::optional<double> time) const {
    if (step.has_value() == time.has_value())
      throw py::value_error("eval_grid: give step or time= (one of them)");
    check_step_or_time(step, time);
    const Grid g = grid_for(dims, origin, spacing);
    std::vector<double> v;
    {
      py::gil_scoped_release release;
      if (step) {
        v = seq_.evaluate_grid(*step, g);
      } else {
        MemoryBudget{}.require(g.point_count() * (sizeof(Vec3) + sizeof(double)),
                               "eval_grid at a time");
        std::vector<Vec3> points(g.point_count());
        for (int k = 0; k < g.dims[2]; ++k)
          for (int j = 0; j < g.dims[1]; ++j)
            for (int i = 0; i < g.dims[0]; ++i) {
              const Vec3 p = g.position(i, j, k);
              points[g.index(i, j, k)] = p;
            }
        v = evaluate_at_time(seq_, *time, points);
      }
    }
    auto flat = to_numpy(std::move(v));
    return flat.reshape({py::ssize_t(g.dims[2]), py::ssize_t(g.dims[1]), py::ssize_t(g.dims[0])});
  }

  // The functions of L(step) as a structured array (unit coordinates, the step's I-frame's
  // normalisation: f = offset + scale · Σ λ φ).
  py::array functions(std::size_t step) const {
    if (step >= seq_.size())
      throw py::value_error(path_ + ": step " + std::to_string(step) + " out of range");
    const std::vector<Gaussian> list = seq_.functions_for(step);
    py::list fields;
    fields.append(py::make_tuple("weight", "f4"));
    fields.append(py::make_tuple("center", "f4", py::make_tuple(3)));
    fields.append(py::make_tuple("sigma", "f4", py::make_tuple(3)));
    fields.append(py::make_tuple("rotation", "f4", py::make_tuple(4)));
    const py::dtype dt = py::dtype::from_args(fields);
    py::array out(dt, std::vector<py::ssize_t>{py::ssize_t(list.size())});
    auto* p = static_cast<float*>(out.mutable_data());
    for (const Gaussian& g : list) {
      *p++ = g.weight;
      for (int a = 0; a < 3; ++a) *p++ = g.center[a];
      for (int a = 0; a < 3; ++a) *p++ = g.sigma[a];
      *p++ = g.rotation.w, *p++ = g.rotation.x, *p++ = g.rotation.y, *p++ = g.rotation.z;
    }
    return out;
  }

 private:
  // ValueError naming the file for a step out of range or a time outside the steps' times.
  void check_step_or_time(std::optional<std::size_t> step, std::optional<double> time) const {
    if (step && *step >= seq_.size())
      throw py::value_error(path_ + ": step " + std::to_string(*step) + " out of range (" +
                            std::to_string(seq_.size()) + " steps)");
    if (time) {
      try {
        (void)locate_time(seq_, *time);
      } catch (const Error& e) {
        throw py::value_error(path_ + ": " + e.what());
      }
    }
  }

  Sequence seq_;
  std::string path_;
  mutable std::optional<std::string> info_;  // the JSON text, read on first use
};

// A series Python hands over one step at a time: shared points, the values of step t taken from
// an iterator when the encoder reads step t (with the GIL held for that), so a generator streams.
class IteratorSeries final : public Series {
 public:
  IteratorSeries(std::vector<Vec3> points, py::iterator steps, std::size_t count,
                 std::vector<double> times)
      : points_(std::make_shared<PointSet>()),
        steps_(std::move(steps)),
        count_(count),
        times_(std::move(times)) {
    points_->positions = std::move(points);
  }
  std::size_t step_count() const override { return count_; }
  Samples read_step(std::size_t i) override {
    py::gil_scoped_acquire gil;
    if (steps_ == py::iterator::sentinel())
      throw py::value_error("values: ended after " + std::to_string(i) + " steps, not " +
                            std::to_string(count_));
    const Values a = py::cast<Values>(*steps_);
    ++steps_;
    if (a.ndim() != 1 || std::size_t(a.shape(0)) != points_->size())
      throw py::value_error("values: step " + std::to_string(i) + " has " +
                            std::to_string(a.size()) + " values for " +
                            std::to_string(points_->size()) + " points");
    Samples s;
    s.points = points_;
    s.values.assign(a.data(), a.data() + a.size());
    for (std::size_t k = 0; k < s.values.size(); ++k)
      if (!std::isfinite(s.values[k]))
        throw py::value_error("values: step " + std::to_string(i) + ", point " + std::to_string(k) +
                              " is not finite");
    s.time = times_.empty() ? double(i) : times_[i];
    s.source = "numpy step " + std::to_string(i);
    return s;
  }
  std::string description() const override {
    return "numpy series (" + std::to_string(count_) + " steps of " +
           std::to_string(points_->size()) + " points)";
  }

 private:
  std::shared_ptr<PointSet> points_;
  py::iterator steps_;
  std::size_t count_;
  std::vector<double> times_;
};

std::vector<std::vector<float>> steps_of(const py::object& values, std::size_t n) {
  std::vector<std::vector<float>> out;
  for (const py::handle& step : values) {
    const Values a = py::cast<Values>(step);
    if (a.ndim() != 1 || std::size_t(a.shape(0)) != n)
      throw py::value_error("values: step " + std::to_string(out.size()) + " has " +
                            std::to_string(a.size()) + " values for " + std::to_string(n) +
                            " points");
    out.emplace_back(a.data(), a.data() + a.size());
  }
  if (out.empty()) throw py::value_error("values: no steps");
  return out;
}

// funcvol::Error (a file's problem) reaches Python as OSError through the module's translator.
PySequence open_file(const std::string& path) { return PySequence(read_sequence(path), path); }

// funcvol.encode: the CLI's options by keyword (codec/encode_request.h checks them), a series
// streamed from a Python iterable, the file written atomically.
PySequence encode_numpy(const Points& points, const py::object& values, const std::string& path,
                        std::optional<double> error, std::optional<double> abs_error,
                        const std::string& normalize, const std::string& temporal,
                        std::optional<std::string> modes, int gof,
                        std::optional<std::vector<double>> times, std::optional<std::size_t> steps,
                        bool overwrite, const std::string& field, std::optional<int> threads,
                        const py::object& progress, const py::kwargs& options) {
  std::vector<Vec3> p = points_of(points, "points");
  if (p.empty()) throw py::value_error("points: no points (an (N, 3) array with N ≥ 1)");
  std::size_t count = 0;
  if (steps)
    count = *steps;
  else if (py::hasattr(values, "__len__"))
    count = py::len(values);
  else
    throw py::value_error("values has no len() (a generator?): give steps=");
  if (count == 0) throw py::value_error("values: no steps");
  if (times && times->size() != count)
    throw py::value_error("times: " + std::to_string(times->size()) + " times for " +
                          std::to_string(count) + " steps");
  if (threads && (*threads < 0 || *threads > 4096))
    throw py::value_error("threads must be in 0..4096 (0: all cores)");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::value_error("progress must be callable as progress(done, total)");
  EncodeRequest request;
  request.error = error;
  request.abs_error = abs_error;
  request.normalize = normalize;
  request.temporal = temporal;
  request.modes = std::move(modes);
  request.gof = gof;
  for (const auto& [key, value] : options) {
    const std::string k = py::cast<std::string>(key);
    if (k == "alpha")
      request.alpha = py::cast<double>(value);
    else if (k == "norm")
      request.norm = py::cast<std::string>(value);
    else if (k == "pframe_norm")
      request.pframe_norm = py::cast<std::string>(value);
    else if (k == "basis")
      request.basis = py::cast<std::string>(value);
    else if (k == "max_functions")
      request.max_functions = py::cast<std::uint32_t>(value);
    else if (k == "coarse_to_fine")
      request.coarse_levels = py::cast<int>(value);
    else if (k == "format_version")
      request.format_version = py::cast<std::uint32_t>(value);
    else if (k == "quant_budget")
      request.quant_budget = py::cast<double>(value);
    else if (k == "axis_scale") {
      const auto w = py::cast<std::vector<double>>(value);
      if (w.size() != 3) throw py::value_error("axis_scale: three weights (x, y, z)");
      request.axis_scale = std::array<double, 3>{w[0], w[1], w[2]};
    } else if (k == "min_points_per_function")
      request.min_points_per_function = py::cast<double>(value);
    else if (k == "code_economy")
      request.economise_codes = py::cast<bool>(value);
    else if (k == "smooth_iframes")
      request.smooth_iframes = py::cast<bool>(value);
    else
      throw py::value_error("encode: unknown option '" + k +
                            "' (alpha, norm, pframe_norm, basis, max_functions, coarse_to_fine, "
                            "format_version, quant_budget, axis_scale, min_points_per_function, "
                            "code_economy, smooth_iframes)");
  }
  EncodeOptions encode_options;
  try {
    encode_options = request.options();
  } catch (const Error& e) {
    throw py::value_error(e.what());
  }
  if (!overwrite && std::filesystem::exists(path)) {
    PyErr_SetString(PyExc_FileExistsError,
                    (path + ": exists; pass overwrite=True to replace it").c_str());
    throw py::error_already_set();
  }
  IteratorSeries series(std::move(p), py::iter(values), count,
                        times.value_or(std::vector<double>{}));
  {
    // OpenMP's team size is the calling thread's setting: set for this call, then restored.
    struct ThreadsFor {
      int saved = default_threads();
      explicit ThreadsFor(std::optional<int> n) {
        if (n) set_default_threads(*n);
      }
      ~ThreadsFor() { set_default_threads(saved); }
    } threads_for(threads);
    py::gil_scoped_release release;
    std::unique_ptr<ContainerWriter> writer;
    EncodeCallbacks callbacks;
    callbacks.begin = [&](const SequenceInfo& info) {
      SequenceInfo named = info;
      named.field = field;
      writer = std::make_unique<ContainerWriter>(path, named, overwrite);
    };
    callbacks.warning = [&](const std::string& w) {
      py::gil_scoped_acquire gil;
      if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
    };
    std::size_t done = 0;
    callbacks.frame = [&](const Frame& f, const StepReport&) {
      writer->write_frame(f);
      ++done;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C stops the work
      if (!progress.is_none()) progress(done, count);
    };
    (void)encode_series(series, encode_options, callbacks);
    writer->finish();
  }
  return open_file(path);
}

}  // namespace

PYBIND11_MODULE(funcvol, m) {
  m.doc() =
      "funcvol: time-varying scattered volume data as sums of ellipsoidal Gaussians.\n\n"
      "open(path) reads an .fvol file; encode(points, values, path) writes one from numpy.";
  m.attr("__version__") = FUNCVOL_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const OptionError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const Error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<PySequence>(m, "Sequence", "An encoded series, read from an .fvol file.")
      .def("__len__", &PySequence::size, "The number of steps.")
      .def_property_readonly("times", &PySequence::times, "Each step's time (float64 array).")
      .def_property_readonly("info", &PySequence::info,
                             "What `funcvol info --json` says of the file: settings, field, "
                             "source, bounds, bytes and per-frame statistics (a dict).")
      .def_property_readonly("frames", &PySequence::frames,
                             "info['frames']: per frame kind, functions, bytes, e_max, e_rms, "
                             "… (dicts; e_max_prev None where not measured).")
      .def(
          "eval",
          [](const PySequence& s, const Points& points, std::optional<std::size_t> step,
             std::optional<double> time) {
            return to_numpy(s.eval(points_of(points, "points"), step, time));
          },
          py::arg("points"), py::kw_only(), py::arg("step") = py::none(),
          py::arg("time") = py::none(),
          "Values (float64, data units) at an (N, 3) array of world points, at a step index or "
          "at a time between the first step's and the last's.")
      .def("eval_grid", &PySequence::eval_grid, py::arg("step") = py::none(),
           py::arg("dims") = py::none(), py::arg("origin") = py::none(),
           py::arg("spacing") = py::none(), py::kw_only(), py::arg("time") = py::none(),
           "Values (float64) on a grid as an (nz, ny, nx) array, at a step or at a time between "
           "steps (time=); dims (nx, ny, nz) default to the input's grid, else 64³ over the "
           "data's bounds (see grid()).")
      .def("grid", &PySequence::grid, py::arg("dims") = py::none(),
           "The grid eval_grid(dims=dims) evaluates on, as a dict of dims (nx, ny, nz), origin "
           "and spacing (world units).")
      .def("functions", &PySequence::functions, py::arg("step"),
           "The functions step `step` is evaluated from, as a structured array (weight, center, "
           "sigma, rotation) in unit coordinates.");

  m.def("open", &open_file, py::arg("path"),
        "Reads an .fvol file. Raises OSError naming the file and the problem.");

  m.def("encode", &encode_numpy, py::arg("points"), py::arg("values"), py::arg("path"),
        py::kw_only(), py::arg("error") = py::none(), py::arg("abs") = py::none(),
        py::arg("normalize") = "range", py::arg("temporal") = "de", py::arg("modes") = py::none(),
        py::arg("gof") = 16, py::arg("times") = py::none(), py::arg("steps") = py::none(),
        py::arg("overwrite") = false, py::arg("field") = "", py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        "Encodes a series: points (N, 3); values a (T, N) array, a sequence of (N,) arrays, or "
        "any iterable of them (a generator with steps=T: each step is taken when the encoder "
        "reaches it, so the series need not fit in memory) into the .fvol file `path` (written "
        "whole or not at all; an existing file only with overwrite=True); `field` names the "
        "values (decoders name their arrays after it). error: e_th, relative (default 0.05, or "
        "none when abs is given); abs: max |decoded − input| in the data's units (both hold "
        "when both are given). Options as `funcvol encode`: error, abs, "
        "normalize, temporal, modes, gof, and as keywords alpha, norm, pframe_norm, basis, "
        "max_functions, coarse_to_fine, format_version, quant_budget, axis_scale (x, y, z), "
        "min_points_per_function (a UserWarning when the axes' spacing differs >10×), "
        "code_economy (False: as --no-code-economy), smooth_iframes (False: as "
        "--no-smooth-iframes). "
        "threads: as --threads "
        "(default: OMP_NUM_THREADS, else all cores); progress: called as progress(done, total) "
        "after each step (an exception it raises stops the encoding). Returns the Sequence "
        "read back.");

  m.def(
      "verify",
      [](const PySequence& s, const Points& points, const py::object& values) {
        const std::vector<Vec3> p = points_of(points, "points");
        const std::vector<std::vector<float>> v = steps_of(values, p.size());
        if (v.size() != s.size())
          throw py::value_error("values: " + std::to_string(v.size()) + " steps, the file has " +
                                std::to_string(s.size()));
        py::list out;
        for (std::size_t t = 0; t < v.size(); ++t) {
          const ValueScaling norm = value_scaling_of(v[t], s.sequence().info.settings.normalize);
          std::vector<double> decoded;
          {
            py::gil_scoped_release release;
            decoded = s.sequence().evaluate(t, p);
          }
          const ErrorMeasure e = measure_errors(v[t], decoded, norm.scale);
          out.append(py::make_tuple(e.e_max, e.e_rms));
        }
        return out;
      },
      py::arg("sequence"), py::arg("points"), py::arg("values"),
      "Per step (e_max, e_rms) of the file against the data, normalised as the file was.");
}
