// File formats: ASF skeletons, AMC motions (posegeo.Motion), BVH (posegeo.BvhMotion),
// and writing curves (geodesics) back as AMC or BVH.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>

#include "bindings.hpp"
#include "posegeo/io/amc.hpp"
#include "posegeo/io/asf.hpp"
#include "posegeo/io/bvh.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/output_files.hpp"

namespace posegeo::python {

namespace {

using Path = std::filesystem::path;

constexpr const char* kChannelNames[] = {"Xposition", "Yposition", "Zposition",
                                         "Xrotation", "Yrotation", "Zrotation"};

// A Motion of `theta` (frames × dofs) with the root at the origin, identity
// orientation, frames numbered from 1 (how the CLI writes a geodesic).
std::shared_ptr<Motion> make_motion(const CArray& theta, std::optional<CArray> root, double fps,
                                    std::string source, Eigen::Index dofs = -1) {
  if (!(fps > 0) || !std::isfinite(fps)) value_error("fps must be a positive number");
  auto m = std::make_shared<Motion>();
  m->theta = as_matrix(theta, "theta", dofs);
  const Eigen::Index n = m->theta.rows();
  if (root) {
    m->root = as_matrix(*root, "root", 6);
    if (m->root.rows() != n)
      value_error("root: expected an array of shape (" + std::to_string(n) + ", 6), got shape " +
                  shape_text(*root));
  } else {
    m->root = RowMatrixXd::Zero(n, 6);
  }
  m->fps = fps;
  m->source = std::move(source);
  m->frame_numbers.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) m->frame_numbers[i] = i + 1;
  return m;
}

// The CLI's rule for every file Python writes (docs/limits.md, "Outputs"): never over one of its
// inputs (the skeleton's and the motion's files, by identity); ValueError before any work.
void check_written(const std::string& path, const std::vector<std::string>& inputs) {
  check_outputs({path}, inputs);
}

void check_motion_fits(const Motion& motion, const Skeleton& s) {
  if (motion.dofs() != s.dofs)
    value_error("motion has " + std::to_string(motion.dofs()) + " dofs per frame, skeleton '" + s.name +
                "' has " + std::to_string(s.dofs));
  if (motion.root.rows() != motion.theta.rows() || motion.root.cols() != 6)
    value_error("motion.root must have shape (frames, 6)");
}

std::string motion_repr(const Motion& m) {
  return "<posegeo.Motion from '" + m.source + "': " + std::to_string(m.frames()) + " frames × " +
         std::to_string(m.dofs()) + " dofs at " + py::str(py::float_(m.fps)).cast<std::string>() + " Hz>";
}

py::array bvh_positions(const BvhMotion& b, py::object frame) {
  const int frames = b.frames(), joints = b.num_joints();
  if (!frame.is_none()) {
    long f = frame.cast<long>();
    if (f < 0) f += frames;
    if (f < 0 || f >= frames)
      throw py::index_error("frame " + py::str(frame).cast<std::string>() + " is out of range for " +
                            std::to_string(frames) + " frames");
    py::array_t<double> out({py::ssize_t(joints), py::ssize_t(3)});
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(out.mutable_data(), joints, 3) =
        b.positions(static_cast<int>(f));
    return out;
  }
  py::array_t<double> out({py::ssize_t(frames), py::ssize_t(joints), py::ssize_t(3)});
  double* p = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (int f = 0; f < frames; ++f)
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(p + std::size_t(f) * joints * 3,
                                                                            joints, 3) = b.positions(f);
  }
  return out;
}

}  // namespace

void init_io(py::module_& m) {
  // ---- Motion -------------------------------------------------------------
  py::class_<Motion, std::shared_ptr<Motion>> motion_cls(m, "Motion", R"doc(
Joint angles of every frame of a motion, in radians (see :func:`load_amc`).

``theta`` (frames × dofs) and ``root`` (frames × 6) are views of the motion's own
memory: no copy is made, and the arrays keep the motion alive.
)doc");
  motion_cls.attr("__module__") = "posegeo";
  motion_cls.def(py::init([](const CArray& theta, std::optional<CArray> root, double fps, std::string source) {
             return make_motion(theta, std::move(root), fps, std::move(source));
           }),
           py::arg("theta"), py::arg("root") = py::none(), py::arg("fps") = 120.0, py::arg("source") = "",
           R"doc(Motion(theta, root=None, fps=120.0, source='')

A motion from poses θ (frames × dofs, radians), e.g. a geodesic curve. `root`
(frames × 6: TX TY TZ in length units, RX RY RZ in radians) defaults to the
origin with identity orientation. Frames are numbered 1, 2, ...)doc")
      .def_property_readonly(
          "theta", [](py::object self) { return view(self.cast<Motion&>().theta, self); },
          "Pose parameters θ, frames × dofs float64 (radians), a view of the motion's memory.")
      .def_property_readonly(
          "root", [](py::object self) { return view(self.cast<Motion&>().root, self); },
          "Root channels, frames × 6 float64: TX TY TZ (length unit) RX RY RZ (radians), a view.")
      .def_readwrite("fps", &Motion::fps, "Frame rate in Hz (AMC files carry none: 120 unless told otherwise).")
      .def_readwrite("source", &Motion::source, "The file it was read from.")
      .def_property_readonly("frames", &Motion::frames, "Number of frames.")
      .def_property_readonly("dofs", &Motion::dofs, "Number of pose parameters per frame.")
      .def_property_readonly(
          "frame_numbers",
          [](const Motion& mo) {
            py::array_t<std::int64_t> out(py::ssize_t(mo.frame_numbers.size()));
            for (std::size_t i = 0; i < mo.frame_numbers.size(); ++i) out.mutable_data()[i] = mo.frame_numbers[i];
            return out;
          },
          "Frame numbers as in the file (AMC: 1, 2, ...), int64.")
      .def("__len__", &Motion::frames)
      .def("__repr__", &motion_repr);

  // ---- ASF / AMC ----------------------------------------------------------
  m.def(
      "load_asf",
      [](const Path& path) {
        std::string p = path.string();
        py::gil_scoped_release release;
        return std::make_shared<Skeleton>(read_asf(p));
      },
      py::arg("path"),
      R"doc(load_asf(path) -> Skeleton

Reads an ASF skeleton file (plain or gzipped, CRLF or LF).
Raises FormatError("FILE:LINE: message") on bad input.)doc");

  m.def(
      "parse_asf",
      [](const std::string& text, const std::string& name) {
        py::gil_scoped_release release;
        return std::make_shared<Skeleton>(parse_asf(text, name));
      },
      py::arg("text"), py::arg("name") = "<string>",
      R"doc(parse_asf(text, name='<string>') -> Skeleton

Parses ASF text already in memory; `name` stands for the file in error messages.)doc");

  m.def(
      "load_amc",
      [](const Path& path, const Skeleton& s, double fps) {
        if (!(fps > 0) || !std::isfinite(fps)) value_error("fps must be a positive number");
        std::string p = path.string();
        py::gil_scoped_release release;
        return std::make_shared<Motion>(read_amc(p, s, fps));
      },
      py::arg("path"), py::arg("skeleton"), py::arg("fps") = 120.0,
      R"doc(load_amc(path, skeleton, fps=120.0) -> Motion

Reads every frame of an AMC motion (``.amc`` or ``.amc.gz``) of `skeleton`.
AMC files carry no frame rate: `fps` is stored in the motion (CMU: 120).
Raises FormatError("FILE:LINE: message") on bad input (missing bone, NaN,
frame numbers out of order, ...).)doc");

  m.def(
      "parse_amc",
      [](const std::string& text, const Skeleton& s, const std::string& name, double fps) {
        if (!(fps > 0) || !std::isfinite(fps)) value_error("fps must be a positive number");
        py::gil_scoped_release release;
        return std::make_shared<Motion>(parse_amc(text, s, name, fps));
      },
      py::arg("text"), py::arg("skeleton"), py::arg("name") = "<string>", py::arg("fps") = 120.0,
      R"doc(parse_amc(text, skeleton, name='<string>', fps=120.0) -> Motion

Parses AMC text already in memory; `name` stands for the file in error messages.)doc");

  m.def(
      "retarget",
      [](const Motion& motion, const Skeleton& from, const Skeleton& to) {
        return std::make_shared<Motion>(retarget(motion, from, to));
      },
      py::arg("motion"), py::arg("source_skeleton"), py::arg("target_skeleton"),
      R"doc(retarget(motion, source_skeleton, target_skeleton) -> Motion

Reads a motion's angles by bone name onto another skeleton of the same topology
(the cross-subject rule: F is then evaluated on `target_skeleton`).
Raises FormatError when the bones or dof layouts do not match.)doc");

  m.def(
      "write_amc",
      [](const Path& path, const Skeleton& s, const Motion& motion) {
        check_motion_fits(motion, s);
        std::string p = path.string();
        check_written(p, {s.source, motion.source});
        py::gil_scoped_release release;
        write_amc(p, motion, s);
      },
      py::arg("path"), py::arg("skeleton"), py::arg("motion"),
      R"doc(write_amc(path, skeleton, motion)

Writes an AMC file (``:FULLY-SPECIFIED``, ``:DEGREES``, frames numbered from 1),
whole or not at all, never over the skeleton's or the motion's own file (ValueError,
the CLI's output rules); a ``.gz`` path is gzipped. `motion` is a Motion or an array
of poses θ (frames × dofs, radians), such as a geodesic curve: the root is then
at the origin with identity orientation.)doc");
  m.def(
      "write_amc",
      [](const Path& path, const Skeleton& s, const CArray& theta) {
        auto motion = make_motion(theta, std::nullopt, 120.0, path.string(), s.dofs);
        std::string p = path.string();
        check_written(p, {s.source});
        py::gil_scoped_release release;
        write_amc(p, *motion, s);
      },
      py::arg("path"), py::arg("skeleton"), py::arg("theta"));

  // ---- BVH ----------------------------------------------------------------
  py::class_<BvhMotion, std::shared_ptr<BvhMotion>> bvh_cls(m, "BvhMotion", R"doc(
A BVH file: its own skeleton (joints with offsets and channels, End Sites
included, file order) and the channel values of every frame (see :func:`load_bvh`).
)doc");
  bvh_cls.attr("__module__") = "posegeo";
  bvh_cls.def_readonly("source", &BvhMotion::source, "The file it was read from.")
      .def_property_readonly(
          "names",
          [](const BvhMotion& b) {
            std::vector<std::string> n;
            for (const auto& j : b.joints) n.push_back(j.name);
            return n;
          },
          "Joint names in file order; End Sites are named '<parent>_end'.")
      .def_property_readonly(
          "parents",
          [](const BvhMotion& b) {
            std::vector<int> p;
            for (const auto& j : b.joints) p.push_back(j.parent);
            return int_array(p);
          },
          "Parent joint index of every joint (int64, -1 for the root).")
      .def_property_readonly(
          "offsets",
          [](const BvhMotion& b) {
            py::array_t<double> out({py::ssize_t(b.joints.size()), py::ssize_t(3)});
            for (std::size_t i = 0; i < b.joints.size(); ++i)
              for (int k = 0; k < 3; ++k) out.mutable_data()[3 * i + k] = b.joints[i].offset[k];
            return out;
          },
          "OFFSET of every joint (joints × 3).")
      .def_property_readonly(
          "end_sites",
          [](const BvhMotion& b) {
            py::array_t<bool> out(py::ssize_t(b.joints.size()));
            for (std::size_t i = 0; i < b.joints.size(); ++i) out.mutable_data()[i] = b.joints[i].end_site;
            return out;
          },
          "Whether each joint is an End Site (bool array).")
      .def_property_readonly(
          "channels",
          [](const BvhMotion& b) {
            std::vector<std::vector<std::string>> c;
            for (const auto& j : b.joints) {
              c.emplace_back();
              for (BvhChannel ch : j.channels) c.back().push_back(kChannelNames[static_cast<int>(ch)]);
            }
            return c;
          },
          "CHANNELS of every joint, e.g. ['Zrotation', 'Xrotation', 'Yrotation'].")
      .def_property_readonly(
          "channel_offsets",
          [](const BvhMotion& b) {
            std::vector<int> c;
            for (const auto& j : b.joints) c.push_back(j.channel_offset);
            return int_array(c);
          },
          "Column of each joint's first channel in `values` (int64).")
      .def_property_readonly(
          "values", [](py::object self) { return view(self.cast<BvhMotion&>().values, self); },
          "Channel values, frames × channels float64 as in the file (degrees, lengths), a view.")
      .def_readonly("frame_time", &BvhMotion::frame_time, "Seconds per frame (`Frame Time`).")
      .def_property_readonly("fps", &BvhMotion::fps, "Frame rate, 1 / frame_time.")
      .def_property_readonly("frames", &BvhMotion::frames, "Number of frames.")
      .def_property_readonly("joints", &BvhMotion::num_joints, "Number of joints, End Sites included.")
      .def_property_readonly("rotation_dofs", &BvhMotion::rotation_dofs,
                             "Rotation channels of every joint but the root.")
      .def("positions", &bvh_positions, py::arg("frame") = py::none(),
           R"doc(positions(frame=None) -> ndarray

Global positions of every joint (End Sites included): joints × 3 for one frame
(negative indices count from the end), frames × joints × 3 when `frame` is None.)doc")
      .def("__len__", &BvhMotion::frames)
      .def("__repr__", [](const BvhMotion& b) {
        return "<posegeo.BvhMotion from '" + b.source + "': " + std::to_string(b.num_joints()) + " joints, " +
               std::to_string(b.frames()) + " frames>";
      });

  m.def(
      "load_bvh",
      [](const Path& path) {
        std::string p = path.string();
        py::gil_scoped_release release;
        return std::make_shared<BvhMotion>(read_bvh(p));
      },
      py::arg("path"),
      R"doc(load_bvh(path) -> BvhMotion

Reads a BVH file (its skeleton and motion). Raises FormatError on bad input.)doc");

  m.def(
      "parse_bvh",
      [](const std::string& text, const std::string& name) {
        py::gil_scoped_release release;
        return std::make_shared<BvhMotion>(parse_bvh(text, name));
      },
      py::arg("text"), py::arg("name") = "<string>",
      "parse_bvh(text, name='<string>') -> BvhMotion\n\nParses BVH text already in memory.");

  m.def(
      "to_bvh",
      [](const Skeleton& s, const Motion& motion) {
        check_motion_fits(motion, s);
        return std::make_shared<BvhMotion>(make_bvh(motion, s));
      },
      py::arg("skeleton"), py::arg("motion"),
      R"doc(to_bvh(skeleton, motion) -> BvhMotion

Converts an ASF skeleton and its motion to BVH: one JOINT per bone, ZXY rotation
channels, End Sites at leaf bone ends, so the BVH joint positions are exactly
the ASF joint positions of F(θ).)doc");

  m.def(
      "write_bvh",
      [](const Path& path, const Skeleton& s, const Motion& motion) {
        check_motion_fits(motion, s);
        std::string p = path.string();
        check_written(p, {s.source, motion.source});
        py::gil_scoped_release release;
        write_bvh(p, make_bvh(motion, s));
      },
      py::arg("path"), py::arg("skeleton"), py::arg("motion"),
      R"doc(write_bvh(path, skeleton, motion) / write_bvh(path, bvh)

Writes a BVH file whole or not at all, never over the file the skeleton, the motion or
the BvhMotion was read from (ValueError, the CLI's output rules): `motion` (a Motion, or poses θ as an
array frames × dofs such as a geodesic curve) converted on `skeleton` (see
:func:`to_bvh`), or a BvhMotion as it is.)doc");
  m.def(
      "write_bvh",
      [](const Path& path, const Skeleton& s, const CArray& theta) {
        auto motion = make_motion(theta, std::nullopt, 120.0, path.string(), s.dofs);
        std::string p = path.string();
        check_written(p, {s.source});
        py::gil_scoped_release release;
        write_bvh(p, make_bvh(*motion, s));
      },
      py::arg("path"), py::arg("skeleton"), py::arg("theta"));
  m.def(
      "write_bvh",
      [](const Path& path, const BvhMotion& bvh) {
        std::string p = path.string();
        check_written(p, {bvh.source});
        py::gil_scoped_release release;
        write_bvh(p, bvh);
      },
      py::arg("path"), py::arg("bvh"));

  // ---- npy ----------------------------------------------------------------
  m.def(
      "write_npy",
      [](const Path& path, const CArray& a) {
        auto M = as_matrix(a, "array", -1, false);
        std::string p = path.string();
        py::gil_scoped_release release;
        write_npy(p, M);
      },
      py::arg("path"), py::arg("array"),
      "write_npy(path, array)\n\nWrites a 2-D float64 .npy (C order) whole or not at all, as the CLI does.");
  m.def(
      "read_npy",
      [](const Path& path) {
        std::string p = path.string();
        RowMatrixXd M;
        {
          py::gil_scoped_release release;
          M = read_npy(p);
        }
        return copy_rows(M);
      },
      py::arg("path"), "read_npy(path) -> ndarray\n\nReads a 2-D float64 .npy file (as written by the CLI).");
}

}  // namespace posegeo::python
