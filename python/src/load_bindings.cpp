// The one loading path in Python: models of any format, motions on one
// reference model, and pose sets (the rows of a matrix or a k-NN database).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "bindings.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/dataset/frame_selection.hpp"
#include "posegeo/dataset/motion_loader.hpp"
#include "posegeo/dataset/pose_set.hpp"
#include "posegeo/dataset/rows_tsv.hpp"

namespace posegeo::python {
namespace {

using Path = std::filesystem::path;

// frames: None, a "0,10,20" / "A:B" string, or a sequence of ints.
FrameSelection selection_of(const py::object& frames, std::optional<double> fps, std::optional<long> stride) {
  FrameSelection sel;
  if (!frames.is_none()) {
    if (py::isinstance<py::str>(frames)) {
      sel = parse_frames(frames.cast<std::string>());
    } else {
      for (const py::handle& f : frames) {
        if (!py::isinstance<py::int_>(f)) value_error("frames: expected ints, a \"0,10,20\" or \"A:B\" string");
        sel.indices.push_back(f.cast<long>());
      }
      if (sel.indices.empty()) value_error("frames: an empty list selects nothing");
    }
  }
  set_rate(sel, fps, stride);
  return sel;
}

// position_tolerance= and position_channels= (the CLI's --position-tolerance, --position-channels).
BvhReading bvh_reading(double position_tolerance, const std::optional<std::string>& position_channels) {
  BvhReading r;
  if (!(std::isfinite(position_tolerance) && position_tolerance >= 0))
    value_error("position_tolerance: expected a finite number >= 0");
  r.position_tolerance = position_tolerance;
  if (position_channels && *position_channels != "ignore")
    value_error("position_channels: expected None or \"ignore\", not \"" + *position_channels + "\"");
  r.ignore_positions = position_channels.has_value();
  return r;
}

constexpr const char* kReadingDoc =
    "`position_tolerance` (relative to the skeleton's height, default 1e-9) and\n"
    "`position_channels` (None, or \"ignore\": rotations only) say how BVH position\n"
    "channels are read: a joint's position channels are its local translation in\n"
    "place of OFFSET (Blender's reading; three.js adds them); below the root, ones\n"
    "that stay within the tolerance are placement, ones that vary more raise\n"
    "FormatError unless \"ignore\" places each joint by its first frame's values.";

}  // namespace

void init_load(py::module_& m) {
  py::class_<PoseSet, std::shared_ptr<PoseSet>>(m, "PoseSet", R"doc(
The selected frames of several motion files on one reference model: the rows of
a distance matrix or a k-NN database (made by :func:`load`).)doc")
      .def_property_readonly("skeleton", [](const PoseSet& p) { return std::const_pointer_cast<Skeleton>(p.model); },
                             "The reference model every row is on.")
      .def_property_readonly("theta", [](py::object self) { return view(self.cast<PoseSet&>().theta, self); },
                             "Poses θ, rows × dofs (radians), a view.")
      .def_property_readonly("root", [](py::object self) { return view(self.cast<PoseSet&>().root, self); },
                             "Root channels TX TY TZ RX RY RZ per row (global pose), a view.")
      .def_readonly("files", &PoseSet::files, "The motion files, in the order given.")
      .def_readonly("trials", &PoseSet::trials, "Per file: its name without folder and extensions.")
      .def_readonly("fps", &PoseSet::fps, "Per file: its frame rate.")
      .def_property_readonly("motion", [](const PoseSet& p) { return int_array(p.row_motions()); },
                             "Per row: the index of its file (int64).")
      .def_property_readonly("frame",
                             [](const PoseSet& p) {
                               std::vector<int> f(p.rows.size());
                               for (std::size_t r = 0; r < f.size(); ++r) f[r] = p.rows[r].frame;
                               return int_array(f);
                             },
                             "Per row: its 0-based frame index in its file (int64).")
      .def_property_readonly("time",
                             [](const PoseSet& p) {
                               Eigen::VectorXd t(static_cast<Eigen::Index>(p.rows.size()));
                               for (std::size_t r = 0; r < p.rows.size(); ++r) t[r] = p.rows[r].time;
                               return copy_vector(t);
                             },
                             "Per row: seconds from the start of its file.")
      .def(
          "labels_tsv",
          [](const PoseSet& p, const std::optional<Path>& path) { return rows_tsv(p, path ? path->string() : ""); },
          py::arg("path") = py::none(),
          "The rows file as `matrix --labels` writes it (header `row file index time trial label`), with "
          "`file` relative to the folder of `path` (default: the current folder).")
      .def("__len__", &PoseSet::size)
      .def("__repr__", [](const PoseSet& p) {
        return "<posegeo.PoseSet: " + std::to_string(p.size()) + " rows of " + std::to_string(p.files.size()) +
               " files on '" + p.model->source + "'>";
      });

  m.def(
      "load",
      [](const std::vector<Path>& files, std::optional<Path> reference, const py::object& frames,
         std::optional<double> fps, std::optional<long> stride, std::optional<double> source_fps, int threads,
         double position_tolerance, std::optional<std::string> position_channels) {
        LoadOptions o;
        if (reference) o.reference = reference->string();
        o.source_fps = source_fps;
        o.bvh = bvh_reading(position_tolerance, position_channels);
        const FrameSelection sel = selection_of(frames, fps, stride);
        std::vector<std::string> paths;
        for (const Path& f : files) paths.push_back(f.string());
        py::gil_scoped_release release;
        MotionLoader loader(o);
        return std::make_shared<PoseSet>(load_pose_set(loader, paths, sel, threads));
      },
      py::arg("files"), py::arg("reference") = py::none(), py::arg("frames") = py::none(),
      py::arg("fps") = py::none(), py::arg("stride") = py::none(), py::arg("source_fps") = py::none(),
      py::arg("threads") = 0, py::arg("position_tolerance") = BvhReading{}.position_tolerance,
      py::arg("position_channels") = py::none(),
      (R"doc(load(files, reference=None, frames=None, fps=None, stride=None, source_fps=None, threads=0,
     position_tolerance=1e-9, position_channels=None) -> PoseSet

The selected frames of motion files of any format (.amc/.amc.gz with their ASF,
.bvh) on ONE reference model, read by joint name, the rule the CLI's `matrix`
and the experiments use. `reference` is a .asf or .bvh model (default: the
first file's own); `frames` is "0,10,20", "A:B" (negative from the end) or a
list of ints; `fps` or `stride` down-sample; `source_fps` is the rate of AMC
files (default 120; a BVH has its own). Raises FormatError on bad files or joints
that do not match (listing them), ValueError on selections that cannot be met.
)doc" + std::string(kReadingDoc)).c_str());

  m.def(
      "load_rows",
      [](const Path& path, std::optional<Path> reference, std::optional<double> source_fps, int threads,
         double position_tolerance, std::optional<std::string> position_channels) {
        LoadOptions o;
        if (reference) o.reference = reference->string();
        o.source_fps = source_fps;
        o.bvh = bvh_reading(position_tolerance, position_channels);
        const std::string p = path.string();
        py::gil_scoped_release release;
        const std::vector<RowLabel> rows = read_rows_tsv(p);
        MotionLoader loader(o);
        return std::make_shared<PoseSet>(load_pose_set(loader, rows, threads));
      },
      py::arg("path"), py::arg("reference") = py::none(), py::arg("source_fps") = py::none(),
      py::arg("threads") = 0, py::arg("position_tolerance") = BvhReading{}.position_tolerance,
      py::arg("position_channels") = py::none(),
      R"doc(load_rows(path, reference=None, source_fps=None, threads=0, position_tolerance=1e-9, position_channels=None) -> PoseSet

The rows of a rows file (`posegeo matrix --labels L.tsv`, `posegeo knn`'s
PREFIX.rows.tsv) as a PoseSet, in the file's order: each row's frame of its
file, read onto one reference model as :func:`load` does, with the file's
labels. Relative `file` entries are read from the TSV's own folder. Raises
FormatError naming the file and line on a malformed rows file.)doc");

  m.def(
      "load_model",
      [](const Path& path, double position_tolerance, std::optional<std::string> position_channels) {
        const BvhReading reading = bvh_reading(position_tolerance, position_channels);
        std::string p = path.string();
        py::gil_scoped_release release;
        return std::make_shared<Skeleton>(read_model(p, reading));
      },
      py::arg("path"), py::arg("position_tolerance") = BvhReading{}.position_tolerance,
      py::arg("position_channels") = py::none(),
      (R"doc(load_model(path, position_tolerance=1e-9, position_channels=None) -> Skeleton

A kinematic model from an ASF skeleton or from the hierarchy of a BVH file
(conventions.md, "BVH as a kinematic model").
)doc" + std::string(kReadingDoc)).c_str());

  m.def(
      "load_motion",
      [](const Path& path, std::optional<Path> reference, std::optional<double> source_fps,
         double position_tolerance, std::optional<std::string> position_channels) {
        LoadOptions o;
        if (reference) o.reference = reference->string();
        o.source_fps = source_fps;
        o.bvh = bvh_reading(position_tolerance, position_channels);
        std::string p = path.string();
        py::gil_scoped_release release;
        MotionLoader loader(o);
        return std::make_shared<Motion>(loader.motion(p));
      },
      py::arg("path"), py::arg("reference") = py::none(), py::arg("source_fps") = py::none(),
      py::arg("position_tolerance") = BvhReading{}.position_tolerance, py::arg("position_channels") = py::none(),
      (R"doc(load_motion(path, reference=None, source_fps=None, position_tolerance=1e-9, position_channels=None) -> Motion

Every frame of a motion file (.amc/.amc.gz beside its ASF, or .bvh) on the
`reference` model (.asf or .bvh; default: the file's own), read by joint name.
)doc" + std::string(kReadingDoc)).c_str());
}

}  // namespace posegeo::python
