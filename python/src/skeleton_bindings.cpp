// posegeo.Skeleton: the const kinematic model, read-only from Python.
// (fk, jacobian, metric_tensor are added in kinematics_bindings.cpp.)
#include <pybind11/stl.h>

#include <memory>

#include "bindings.hpp"
#include "posegeo/core/skeleton.hpp"

namespace posegeo::python {

namespace {

std::vector<std::string> bone_names(const Skeleton& s) {
  std::vector<std::string> names;
  names.reserve(s.bones.size());
  for (const Bone& b : s.bones) names.push_back(b.name);
  return names;
}

py::array joint_parents(const Skeleton& s) {
  std::vector<int> p{-1};
  for (const Bone& b : s.bones) p.push_back(b.parent + 1);  // bone b ends at joint b+1; the root bone is -1
  return int_array(p);
}

py::array bone_parents(const Skeleton& s) {
  std::vector<int> p;
  for (const Bone& b : s.bones) p.push_back(b.parent);
  return int_array(p);
}

py::array lengths(const Skeleton& s) {
  py::array_t<double> out(py::ssize_t(s.bones.size()));
  for (std::size_t i = 0; i < s.bones.size(); ++i) out.mutable_data()[i] = s.bones[i].length;
  return out;
}

py::array directions(const Skeleton& s) {
  py::array_t<double> out({py::ssize_t(s.bones.size()), py::ssize_t(3)});
  for (std::size_t i = 0; i < s.bones.size(); ++i)
    for (int k = 0; k < 3; ++k) out.mutable_data()[3 * i + k] = s.bones[i].direction[k];
  return out;
}

py::array dof_bones(const Skeleton& s) { return int_array(s.dof_bone); }

std::string repr(const Skeleton& s) {
  return "<posegeo.Skeleton '" + s.name + "' from '" + s.source + "': " + std::to_string(s.joints()) +
         " joints (" + std::to_string(s.points()) + " points), " + std::to_string(s.num_bones()) + " bones, " +
         std::to_string(s.dofs) + " dofs>";
}

}  // namespace

void init_skeleton(py::module_& m) {
  py::class_<Skeleton, std::shared_ptr<Skeleton>> cls(m, "Skeleton", R"doc(
An ASF kinematic skeleton (read-only), as loaded by :func:`load_asf`.

Joint 0 is the root, joint b+1 is the END point of bone b (ASF ``:bonedata``
order). A pose θ holds every non-root degree of freedom in radians: bones in
``:bonedata`` order, each bone's dofs in the order of its ``dof`` line (CMU: 56
numbers). Lengths are in the ASF length unit (CMU: ``length 0.45``).
)doc");
  cls.attr("__module__") = "posegeo";  // before any def, so signatures read posegeo.Skeleton
  cls.def_property_readonly("name", [](const Skeleton& s) { return s.name; }, "The ASF ``:name``.")
      .def_property_readonly("source", [](const Skeleton& s) { return s.source; }, "The file it was read from.")
      .def_property_readonly("length_unit", [](const Skeleton& s) { return s.length_unit; },
                             "``:units length`` (CMU: 0.45; metres = value / 0.45 * 0.0254).")
      .def_property_readonly("joints", &Skeleton::joints, "Number of joints (root + one per bone; CMU: 31).")
      .def_property_readonly("bones", &Skeleton::num_bones, "Number of bones (CMU: 30).")
      .def_property_readonly("dofs", [](const Skeleton& s) { return s.dofs; }, "Length of θ (CMU: 56).")
      .def_property_readonly("names", &Skeleton::joint_names, "Joint names: 'root', then the bone names.")
      .def_property_readonly("points", &Skeleton::points,
                             "Number of points of F (fk's rows): each distinct place once. ASF: = joints; "
                             "BVH: joints at an earlier joint's place for every θ (a zero OFFSET, or a "
                             "sibling's OFFSET) are not points of their own.")
      .def_property_readonly("point_names", &Skeleton::point_names,
                             "Per point of F: the name of the first joint at that place.")
      .def_property_readonly("point_joints", [](const Skeleton& s) { return int_array(s.point_joints); },
                             "Per point of F: its joint index (int64).")
      .def_property_readonly("bone_names", &bone_names, "Bone names in ``:bonedata`` order.")
      .def_property_readonly("parents", &joint_parents,
                             "Parent joint index of every joint (int64, -1 for the root): the joint at the "
                             "start of the bone that ends at this joint.")
      .def_property_readonly("bone_parents", &bone_parents,
                             "Parent bone index of every bone (int64, -1 when it hangs from the root).")
      .def_property_readonly("dof_names", &Skeleton::dof_names, "Names of θ's entries: 'bone.rx' etc.")
      .def_property_readonly("dof_bones", &dof_bones, "Bone index of every entry of θ (int64).")
      .def_property_readonly("lengths", &lengths, "Bone lengths (bones,), ASF length unit.")
      .def_property_readonly("directions", &directions,
                             "Rest directions d_b of the bones (bones × 3), global frame, as written in the file.")
      .def_property_readonly(
          "lower_limits", [](const Skeleton& s) { return copy_vector(s.lower_limits()); },
          "Lower joint limits per dof (dofs,), radians; -inf where the ASF gives none.")
      .def_property_readonly(
          "upper_limits", [](const Skeleton& s) { return copy_vector(s.upper_limits()); },
          "Upper joint limits per dof (dofs,), radians; +inf where the ASF gives none.")
      .def("find_bone", &Skeleton::find_bone, py::arg("name"), "find_bone(name) -> int\n\nIndex of the bone called `name`, -1 when absent.")
      .def("same_topology",
           [](const Skeleton& a, const Skeleton& b) {
             std::string why;
             bool same = same_topology(a, b, &why);
             return py::make_tuple(same, why);
           },
           py::arg("other"),
           "same_topology(other) -> (bool, str)\n\n(True, '') when `other` has the same bones (by name and parent) and dof layout, so that "
           "motions can be read from one onto the other; (False, reason) otherwise.")
      .def("__repr__", &repr);
}

}  // namespace posegeo::python
