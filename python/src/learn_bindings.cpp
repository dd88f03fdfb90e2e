// Learning and statistics on distance matrices: classical MDS, 1-NN,
// medoid-shift, silhouette, cluster accuracy, Mann–Whitney U.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "posegeo/learn/cluster_accuracy.hpp"
#include "posegeo/learn/mds.hpp"
#include "posegeo/learn/medoid_shift.hpp"
#include "posegeo/learn/nearest_neighbour.hpp"
#include "posegeo/learn/silhouette.hpp"
#include "posegeo/stats/mann_whitney.hpp"

namespace posegeo::python {

namespace {

// Result types: named tuples (unpack like tuples, read like objects). The module
// holds them; these are borrowed.
PyObject* mds_result_type = nullptr;
PyObject* bandwidth_search_type = nullptr;
PyObject* mann_whitney_type = nullptr;

PyObject* named_tuple(py::module_& m, const char* name, std::vector<std::string> fields, const char* doc) {
  py::object t = py::module_::import("collections").attr("namedtuple")(name, fields, py::arg("module") = "posegeo");
  t.attr("__doc__") = doc;
  m.attr(name) = t;
  return t.ptr();
}

py::object make(PyObject* type, const py::tuple& values) { return py::reinterpret_borrow<py::object>(type)(*values); }

// The library validates the rest (std::invalid_argument -> ValueError).
Eigen::MatrixXd distance_matrix(const CArray& D) { return as_square(D, "D"); }

py::object mds(const CArray& D, int dims) {
  Eigen::MatrixXd M = distance_matrix(D);
  MdsResult r;
  {
    py::gil_scoped_release release;
    r = classical_mds(M, dims);
  }
  return make(mds_result_type, py::make_tuple(owned_array(std::move(r.coordinates)),
                                              copy_vector(r.eigenvalues),
                                              r.first_component_share));
}

py::object medoid_shift_of(const CArray& D, double bandwidth, bool return_modes) {
  Eigen::MatrixXd M = distance_matrix(D);
  MedoidShiftResult r;
  {
    py::gil_scoped_release release;
    r = medoid_shift(M, bandwidth);
  }
  if (return_modes) return py::make_tuple(int_array(r.labels), int_array(r.modes));
  return int_array(r.labels);
}

py::object bandwidth_search(const CArray& D, int k, int max_steps) {
  Eigen::MatrixXd M = distance_matrix(D);
  std::optional<BandwidthSearch> r;
  {
    py::gil_scoped_release release;
    r = bandwidth_for_clusters(M, k, max_steps);
  }
  if (!r) return py::none();
  return make(bandwidth_search_type, py::make_tuple(r->bandwidth, int_array(r->result.labels),
                                                    int_array(r->result.modes), r->result.clusters, r->steps));
}

}  // namespace

void init_learn(py::module_& m) {
  mds_result_type = named_tuple(m, "MdsResult", {"coordinates", "eigenvalues", "first_component_share"},
                                "Result of classical_mds: coordinates (n × dims), eigenvalues (the largest "
                                "dims of the double-centred matrix), first_component_share.");
  bandwidth_search_type = named_tuple(
      m, "BandwidthSearch", {"bandwidth", "labels", "modes", "clusters", "steps"},
      "Result of bandwidth_for_clusters: the bandwidth found, medoid-shift's labels and modes there, the "
      "number of clusters and the search steps taken.");
  mann_whitney_type = named_tuple(m, "MannWhitneyResult", {"u", "z", "p", "exact"},
                                  "Result of mann_whitney_u: U statistic, normal score z, two-sided p-value, "
                                  "and whether p is exact.");

  m.def("classical_mds", &mds, py::arg("D"), py::arg("dims") = 2,
        R"doc(classical_mds(D, dims=2) -> MdsResult(coordinates, eigenvalues, first_component_share)

Classical (Torgerson) multidimensional scaling of a distance matrix D (n × n):
the `dims`-dimensional coordinates (n × dims) whose distances best match D,
the largest eigenvalues of B = −½·J·D²·J, and the share of the first component.)doc");
  m.def(
      "first_component_share",
      [](const CArray& D) {
        Eigen::MatrixXd M = distance_matrix(D);
        py::gil_scoped_release release;
        return first_component_share(M);
      },
      py::arg("D"),
      "first_component_share(D) -> float\n\nThe share of the first MDS component of distance matrix D "
      "(the paper's fig. 4 statistic).");
  m.def(
      "nearest_neighbours",
      [](const CArray& D, const std::vector<int>& queries, const std::vector<int>& references) {
        Eigen::MatrixXd M = distance_matrix(D);
        std::vector<int> nn;
        {
          py::gil_scoped_release release;
          nn = nearest_neighbours(M, queries, references);
        }
        return int_array(nn);
      },
      py::arg("D"), py::arg("queries"), py::arg("references"),
      R"doc(nearest_neighbours(D, queries, references) -> ndarray

For every row index in `queries`, the index (a row of D, one of `references`)
of its nearest reference by D (int64, one per query).)doc");
  m.def("medoid_shift", &medoid_shift_of, py::arg("D"), py::arg("bandwidth"), py::arg("return_modes") = false,
        R"doc(medoid_shift(D, bandwidth, return_modes=False) -> labels | (labels, modes)

Medoid-shift clustering of the points of distance matrix D with a kernel of
the given bandwidth: a cluster label per point (int64, 0..k-1); with
`return_modes`, also the row index of each cluster's mode.)doc");
  m.def("bandwidth_for_clusters", &bandwidth_search, py::arg("D"), py::arg("k"), py::arg("max_steps") = 60,
        R"doc(bandwidth_for_clusters(D, k, max_steps=60) -> BandwidthSearch | None

Searches a medoid-shift bandwidth that gives exactly `k` clusters; None when
none was found within `max_steps` steps.)doc");
  m.def(
      "silhouette_score",
      [](const CArray& D, const std::vector<int>& labels) {
        Eigen::MatrixXd M = distance_matrix(D);
        py::gil_scoped_release release;
        return silhouette_score(M, labels);
      },
      py::arg("D"), py::arg("labels"),
      "silhouette_score(D, labels) -> float\n\nMean silhouette of the labelled points under distance matrix D "
      "(as sklearn.metrics.silhouette_score(D, labels, metric='precomputed')).");
  m.def(
      "cluster_accuracy",
      [](const std::vector<int>& clusters, const std::vector<int>& classes) {
        return cluster_accuracy(clusters, classes);
      },
      py::arg("clusters"), py::arg("classes"),
      "cluster_accuracy(clusters, classes) -> float\n\nThe fraction of points whose cluster, matched to a "
      "class, agrees with their class.");
  m.def(
      "mann_whitney_u",
      [](const std::vector<double>& x, const std::vector<double>& y) {
        MannWhitneyResult r = mann_whitney_u(x, y);
        return make(mann_whitney_type, py::make_tuple(r.u, r.z, r.p, r.exact));
      },
      py::arg("x"), py::arg("y"),
      R"doc(mann_whitney_u(x, y) -> MannWhitneyResult(u, z, p, exact)

The Mann–Whitney U test of two samples: U (of x), its normal score z, the
two-sided p-value, and whether p is exact (small samples without ties) or from
the normal approximation.)doc");
}

}  // namespace posegeo::python
