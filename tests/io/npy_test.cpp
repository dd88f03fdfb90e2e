// .npy writer/reader, checked against numpy itself (/usr/bin/python3).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "posegeo/core/error.hpp"
#include "posegeo/io/npy.hpp"

namespace posegeo {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "/npy_test_" + std::to_string(::getpid()) + "_" + name;
}

int python(const std::string& code) {
  const std::string cmd = std::string(POSEGEO_PYTHON3) + " - <<'PYEOF'\n" + code + "\nPYEOF\n";
  return std::system(cmd.c_str());
}

TEST(Npy, NumpyReadsWhatWeWrite) {
  Matrix m(3, 4);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) m(i, j) = (i * 4 + j) + 0.1 * (i - j);
  m(2, 3) = -1e-300;
  const std::string p = tmp("a.npy");
  write_npy(p, m);
  {
    std::ifstream in(p, std::ios::binary);
    std::string head(10, '\0');
    in.read(head.data(), 10);
    const int hlen = static_cast<unsigned char>(head[8]) | static_cast<unsigned char>(head[9]) << 8;
    EXPECT_EQ((10 + hlen) % 64, 0);  // data aligned to 64 bytes
  }
  // numpy: shape, dtype, C order and every value (exact).
  std::string code = "import numpy as np\na = np.load('" + p + "')\n"
                     "assert a.shape == (3, 4) and a.dtype == np.float64 and a.flags['C_CONTIGUOUS']\n"
                     "e = np.array([[(i*4+j) + 0.1*(i-j) for j in range(4)] for i in range(3)])\n"
                     "e[2,3] = -1e-300\nassert (a == e).all(), a\n";
  EXPECT_EQ(python(code), 0);
  EXPECT_EQ(read_npy(p), m);
  std::remove(p.c_str());
}

TEST(Npy, EmptyAndStridedMatrices) {
  const std::string p = tmp("e.npy");
  write_npy(p, Matrix(0, 5));
  EXPECT_EQ(python("import numpy as np\nassert np.load('" + p + "').shape == (0, 5)"), 0);
  EXPECT_EQ(read_npy(p).rows(), 0);
  EXPECT_EQ(read_npy(p).cols(), 5);
  Matrix big = Matrix::Random(6, 7);
  write_npy(p, big.block(1, 2, 4, 3));  // outer stride 7
  EXPECT_EQ(read_npy(p), Matrix(big.block(1, 2, 4, 3)));
  std::remove(p.c_str());
}

TEST(Npy, WeReadWhatNumpyWrites) {
  const std::string c = tmp("c.npy"), f = tmp("f.npy"), v = tmp("v.npy");
  ASSERT_EQ(python("import numpy as np\na = np.arange(12.0).reshape(3, 4) / 7\n"
                   "np.save('" + c + "', a)\nnp.save('" + f + "', np.asfortranarray(a))\n"
                   "np.save('" + v + "', np.arange(5.0))"),
            0);
  Matrix want(3, 4);
  for (int i = 0; i < 12; ++i) want.data()[i] = i / 7.0;
  EXPECT_EQ(read_npy(c), want);
  EXPECT_EQ(read_npy(f), want);
  const Matrix vec = read_npy(v);
  EXPECT_EQ(vec.rows(), 5);
  EXPECT_EQ(vec.cols(), 1);
  EXPECT_EQ(vec(4, 0), 4.0);
}

TEST(Npy, BadFilesAreInputErrors) {
  const std::string p = tmp("bad.npy");
  ASSERT_EQ(python("import numpy as np\nnp.save('" + p + "', np.arange(6, dtype=np.int32))"), 0);
  EXPECT_THROW(read_npy(p), InputError);  // not float64
  write_npy(p, Matrix::Ones(4, 4));
  std::string s;
  {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    s = ss.str();
  }
  std::ofstream(p, std::ios::binary) << s.substr(0, s.size() - 8);  // truncated data
  EXPECT_THROW(read_npy(p), InputError);
  std::ofstream(p, std::ios::binary) << "not numpy at all";
  EXPECT_THROW(read_npy(p), InputError);
  std::remove(p.c_str());
  EXPECT_THROW(read_npy(p), InputError);  // missing
}

}  // namespace
}  // namespace posegeo
