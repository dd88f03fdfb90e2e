#pragma once
// Cross-checks against numpy/scipy/sklearn: runs a Python snippet with /usr/bin/python3 on
// input files written by the test and returns what it prints. A missing interpreter or module
// makes the test FAIL (the snippet's stderr is in the message), never skip.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#ifndef POSEGEO_PYTHON3
#define POSEGEO_PYTHON3 "/usr/bin/python3"
#endif

namespace posegeo::test {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Writes `inputs` to files in a fresh temporary folder, runs `script` with their paths as
// sys.argv[1..], returns its stdout. Throws (-> the test fails) on any error.
inline std::string run_python(const std::string& script, const std::vector<std::string>& inputs) {
  char dir_template[] = "/tmp/posegeo_learn_test_XXXXXX";
  const char* dir = mkdtemp(dir_template);
  if (!dir) throw std::runtime_error("run_python: mkdtemp failed");
  const std::string base(dir);
  std::vector<std::string> files;
  {
    std::ofstream(base + "/script.py") << script;
  }
  // One BLAS thread: the machines running the tests are small and shared.
  std::string command = "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 " +
                        std::string(POSEGEO_PYTHON3) + " " + base + "/script.py";
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    files.push_back(base + "/in" + std::to_string(i) + ".txt");
    std::ofstream(files.back(), std::ios::binary) << inputs[i];
    command += " " + files.back();
  }
  command += " > " + base + "/out.txt 2> " + base + "/err.txt";
  const int rc = std::system(command.c_str());
  const std::string out = read_text(base + "/out.txt"), err = read_text(base + "/err.txt");
  for (const auto& f : files) std::remove(f.c_str());
  for (const char* f : {"/script.py", "/out.txt", "/err.txt"}) std::remove((base + f).c_str());
  rmdir(base.c_str());
  if (rc != 0)
    throw std::runtime_error("python cross-check failed (rc " + std::to_string(rc) + ", " +
                             POSEGEO_PYTHON3 + " with numpy/scipy/sklearn needed):\n" + err);
  return out;
}

// Whitespace-separated numbers, 17 significant digits (round-trips doubles).
inline std::string to_text(const Eigen::MatrixXd& M) {
  std::ostringstream os;
  os.precision(17);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) os << (j ? " " : "") << M(i, j);
    os << "\n";
  }
  return os.str();
}

// Raw little-endian float64, row-major: numpy.fromfile(path).reshape(rows, cols). Fast for
// large matrices, where text would dominate the test's run time.
inline std::string to_binary(const Eigen::MatrixXd& M) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R = M;
  return std::string(reinterpret_cast<const char*>(R.data()), sizeof(double) * R.size());
}

template <typename T>
std::string to_text(const std::vector<T>& v) {
  std::ostringstream os;
  os.precision(17);
  for (const T& x : v) os << x << "\n";
  return os.str();
}

inline std::vector<double> parse_numbers(const std::string& text) {
  std::istringstream is(text);
  std::vector<double> v;
  std::string token;
  while (is >> token) v.push_back(std::stod(token));  // stod reads inf/nan too
  return v;
}

// Euclidean distance matrix of the rows of X.
inline Eigen::MatrixXd euclidean_distances(const Eigen::MatrixXd& X) {
  const Eigen::Index n = X.rows();
  Eigen::MatrixXd D(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) D(i, j) = (X.row(i) - X.row(j)).norm();
  return D;
}

}  // namespace posegeo::test
