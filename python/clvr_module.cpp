// The Python module's C++ half, clvr._clvr: Volume (a path, or a NumPy
// array viewed without a copy), render, convert and devices over the public
// C++ API. Flags arrive as (name, text) pairs that python/clvr/__init__.py
// made from keywords, so the API's one parser checks them. clvr::Error
// becomes clvr.Error (a RuntimeError) with the CLI's message; the GIL is
// released while rendering or converting.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "clvr/clvr.h"

namespace py = pybind11;

namespace {

using FlagPairs = std::vector<std::pair<std::string, std::string>>;

clvr::Options toOptions(const FlagPairs& flags) {
  clvr::Options o;
  for (const auto& [name, text] : flags) o.set(name, text);
  return o;
}

[[noreturn]] void inputError(const std::string& message) { throw clvr::Error(clvr::Error::Kind::Input, message); }

/// A volume and, for an array, the array itself: kept alive while the view reads it.
struct PyVolume {
  clvr::Volume volume;
  py::object owner;
};

clvr::SampleType sampleType(const py::array& a) {
  const py::dtype dt = a.dtype();
  const std::string order = py::str(dt.attr("byteorder"));
  const std::string name = py::str(dt.attr("name"));
  const std::string native = py::str(py::module_::import("sys").attr("byteorder"));
  if (order == (native == "little" ? ">" : "<"))
    inputError("array: samples are not in native byte order; pass a.astype(a.dtype.newbyteorder('='))");
  if (name == "uint8") return clvr::SampleType::UInt8;
  if (name == "uint16") return clvr::SampleType::UInt16;
  if (name == "int16") return clvr::SampleType::Int16;
  if (name == "float32") return clvr::SampleType::Float32;
  inputError("array: dtype " + name +
             " is not one clvr renders in place (uint8, uint16, int16, float32); convert it first, "
             "e.g. a.astype(numpy.float32)");
}

PyVolume fromArray(const py::array& a, const std::array<double, 3>& spacing, const std::array<double, 3>& origin) {
  if (a.ndim() != 3)
    inputError("array: expected a 3D array indexed [z][y][x], got " + std::to_string(a.ndim()) + " dimensions");
  if (!(a.flags() & py::array::c_style))
    inputError("array: not C-contiguous; pass numpy.ascontiguousarray(a) (that copies it)");
  const clvr::SampleType t = sampleType(a);
  // C order [z][y][x]: x is the last, fastest axis.
  const std::array<int64_t, 3> dims{int64_t(a.shape(2)), int64_t(a.shape(1)), int64_t(a.shape(0))};
  return PyVolume{clvr::Volume::view(a.data(), t, dims, spacing, origin), a};
}

PyVolume openPath(const std::string& path, const FlagPairs& input) {
  return PyVolume{clvr::Volume::open(path, toOptions(input)), py::none()};
}

/// A C++ callback calling `fn` under the GIL; a Python exception it raises is
/// kept in `raised` and stops the work.
clvr::ProgressCallback progressCallback(py::object fn, std::shared_ptr<py::error_already_set>& raised) {
  if (fn.is_none()) return {};
  auto held = std::make_shared<py::object>(std::move(fn));
  return [held, &raised](const clvr::Progress& p) {
    py::gil_scoped_acquire gil;
    try {
      (*held)(p);
    } catch (py::error_already_set& e) {
      raised = std::make_shared<py::error_already_set>(std::move(e));
      throw std::runtime_error("the progress callback raised an exception");
    }
  };
}

/// Runs `f` without the GIL; re-raises a callback's Python exception as itself.
template <typename F>
auto withoutGil(F&& f, std::shared_ptr<py::error_already_set>& raised) {
  try {
    py::gil_scoped_release release;
    return f();
  } catch (const clvr::Error&) {
    if (raised) throw *raised;
    throw;
  }
}

py::array_t<float> toArray(clvr::Image img) {
  auto* data = new std::vector<float>(std::move(img.rgba));
  py::capsule owner(data, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  const auto w = py::ssize_t(img.width), h = py::ssize_t(img.height);
  return py::array_t<float>({h, w, py::ssize_t(4)}, {w * 16, py::ssize_t(16), py::ssize_t(4)}, data->data(), owner);
}

py::tuple render(const PyVolume& v, const FlagPairs& flags, py::object progress) {
  std::shared_ptr<py::error_already_set> raised;
  const clvr::Options options = toOptions(flags);
  const clvr::ProgressCallback cb = progressCallback(std::move(progress), raised);
  clvr::Stats stats;
  clvr::Image img = withoutGil([&] { return clvr::render(v.volume, options, &stats, cb); }, raised);
  return py::make_tuple(toArray(std::move(img)), stats.json);
}

py::dict convert(const std::string& input, const std::string& output, const FlagPairs& flags, py::object progress) {
  std::shared_ptr<py::error_already_set> raised;
  const clvr::Options options = toOptions(flags);
  const clvr::ProgressCallback cb = progressCallback(std::move(progress), raised);
  const clvr::ConvertResult r = withoutGil([&] { return clvr::convert(input, output, options, cb); }, raised);
  py::dict d;
  d["bricks"] = r.bricks;
  d["levels"] = r.levels;
  d["bytes_read"] = r.bytes_read;
  d["bytes_written"] = r.bytes_written;
  d["seconds"] = r.seconds;
  d["notes"] = r.notes;
  return d;
}

}  // namespace

PYBIND11_MODULE(_clvr, m) {
  m.doc() = "clvr's C++ API; use the clvr package (python/clvr/__init__.py), which takes keywords";
  py::register_exception<clvr::Error>(m, "Error", PyExc_RuntimeError);

  py::class_<clvr::Progress>(m, "Progress", "how far a render or conversion is")
      .def_readonly("stage", &clvr::Progress::stage, "'convert', 'pyramid' or 'render'")
      .def_readonly("unit", &clvr::Progress::unit, "'bytes' or 'blocks'")
      .def_readonly("done", &clvr::Progress::done)
      .def_readonly("total", &clvr::Progress::total)
      .def_readonly("frame", &clvr::Progress::frame)
      .def_readonly("frames", &clvr::Progress::frames)
      .def("__repr__", [](const clvr::Progress& p) {
        return "Progress(" + p.stage + ", " + std::to_string(p.done) + "/" + std::to_string(p.total) + " " + p.unit +
               ")";
      });

  py::class_<PyVolume>(m, "Volume", "a store, an input file, or a NumPy array viewed without a copy")
      .def_static("from_array", &fromArray, py::arg("array"), py::arg("spacing"), py::arg("origin"))
      .def_static("open", &openPath, py::arg("path"), py::arg("input_flags"))
      .def_static("demo", [] { return PyVolume{clvr::Volume::demo(), py::none()}; })
      .def_property_readonly("dims", [](const PyVolume& v) { return v.volume.description().dims; },
                             "samples along x, y, z")
      .def_property_readonly("spacing", [](const PyVolume& v) { return v.volume.description().spacing; })
      .def_property_readonly("origin", [](const PyVolume& v) { return v.volume.description().origin; })
      .def_property_readonly("levels", [](const PyVolume& v) { return v.volume.description().levels; })
      .def_property_readonly("data_address",
                             [](const PyVolume& v) { return reinterpret_cast<uintptr_t>(v.volume.samples()); },
                             "where a view reads its samples (0 for other volumes)");

  m.def("render", &render, py::arg("volume"), py::arg("flags"), py::arg("progress"));
  m.def("convert", &convert, py::arg("input"), py::arg("output"), py::arg("flags"), py::arg("progress"));
  m.def("devices", [] { return clvr::devices(); });
  m.def("version", [] { return clvr::version(); });
  m.def("render_flag_names", [] { return clvr::renderFlagNames(); });
  m.def("input_flag_names", [] { return clvr::inputFlagNames(); });
  m.def("convert_flag_names", [] { return clvr::convertFlagNames(); });
}
