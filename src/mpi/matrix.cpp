// The distance matrix over all ranks into one .npy (mpi_job.hpp).
//
// Blocks of the upper triangle (matrix_blocks) are handed out on demand; each
// rank keeps the blocks it computed, then all write with MPI-IO into one
// temporary file: rank 0 the header (npy_header, as write_npy), every rank the
// rows of its blocks and of their mirror images at their offsets, in rounds of
// at most kRoundBytes per rank (one collective write each: a file view of the
// rank's pieces, sorted by offset). Rank 0 renames the file after every rank has
// written it.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "hand_out.hpp"
#include "job_state.hpp"
#include "mpi_job.hpp"
#include "posegeo/core/error.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/output_files.hpp"
#include "io/temporaries.hpp"

namespace posegeo::mpi {
namespace {

constexpr std::size_t kRoundBytes = std::size_t{64} << 20;

// Blocks: enough (about 8 per rank) that handing them out evens out the ranks'
// times; no smaller than 64 rows (8 for the exact geodesic, whose pairs cost a
// millisecond), so that a block's per-pose set-up stays small beside its pairs;
// no larger than 2048 (a block is computed by all of a rank's threads).
Eigen::Index block_edge(Eigen::Index n, int ranks, Metric metric) {
  const auto per_side = static_cast<Eigen::Index>(std::ceil(std::sqrt(16.0 * ranks)));
  Eigen::Index edge = (n + per_side - 1) / per_side;
  edge = (edge + 7) / 8 * 8;
  return std::clamp<Eigen::Index>(edge, metric == Metric::Geodesic ? 8 : 64, 2048);
}

// One contiguous piece of the file: `len` values from `src` with stride `stride`.
struct Piece {
  MPI_Offset at;
  const double* src;
  Eigen::Index stride, len;
};

// Writes this rank's pieces (sorted by offset) in rounds; MPI's error, or success.
int write_pieces(MPI_File fh, const std::vector<Piece>& pieces) {
  std::vector<std::pair<std::size_t, std::size_t>> rounds;  // [begin, end) of pieces
  for (std::size_t b = 0; b < pieces.size();) {
    std::size_t e = b, bytes = 0;
    while (e < pieces.size() && (e == b || bytes + pieces[e].len * sizeof(double) <= kRoundBytes))
      bytes += static_cast<std::size_t>(pieces[e++].len) * sizeof(double);
    rounds.emplace_back(b, e);
    b = e;
  }
  unsigned long long mine = rounds.size(), all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
  int error = MPI_SUCCESS;
  std::vector<double> buf;
  for (std::size_t r = 0; r < all; ++r) {
    std::vector<int> lens;
    std::vector<MPI_Aint> at;
    buf.clear();
    if (r < rounds.size())
      for (std::size_t i = rounds[r].first; i < rounds[r].second; ++i) {
        const Piece& p = pieces[i];
        lens.push_back(static_cast<int>(p.len));
        at.push_back(static_cast<MPI_Aint>(p.at));
        for (Eigen::Index k = 0; k < p.len; ++k) buf.push_back(p.src[k * p.stride]);
      }
    // A rank with nothing to write this round views the file as plain doubles.
    MPI_Datatype view = MPI_DOUBLE;
    if (!lens.empty()) {
      MPI_Type_create_hindexed(static_cast<int>(lens.size()), lens.data(), at.data(), MPI_DOUBLE, &view);
      MPI_Type_commit(&view);
    }
    // Collective even where this rank has nothing left to write (or has failed).
    int rc = MPI_File_set_view(fh, 0, MPI_DOUBLE, view, "native", MPI_INFO_NULL);
    MPI_Status status;
    const int count = error == MPI_SUCCESS && rc == MPI_SUCCESS ? static_cast<int>(buf.size()) : 0;
    const int wc = MPI_File_write_all(fh, buf.data(), count, MPI_DOUBLE, &status);
    if (view != MPI_DOUBLE) MPI_Type_free(&view);
    if (error == MPI_SUCCESS) error = rc != MPI_SUCCESS ? rc : wc;
    if (error == MPI_SUCCESS && count > 0) {
      int written = 0;
      MPI_Get_count(&status, MPI_DOUBLE, &written);
      if (written != count) error = MPI_ERR_IO;
    }
  }
  return error;
}

}  // namespace

double write_pairwise_npy(const Skeleton& s, const Eigen::Ref<const RowMatrixXd>& thetas, const PairwiseOptions& o,
                          const std::string& path) {
  using detail::job;
  // Every rank has its inputs (or the agreement ends the job with a rank's failure).
  detail::agree(nullptr);
  detail::check_same_everywhere(thetas, "poses");
  const Eigen::Index n = thetas.rows();
  const std::vector<MatrixBlock> blocks = matrix_blocks(n, block_edge(n, job().size, o.metric));
  const std::size_t total = static_cast<std::size_t>(n) * static_cast<std::size_t>(n - (n > 0)) / 2;

  // Compute: blocks on demand, each with this rank's threads.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::pair<std::size_t, Eigen::MatrixXd>> mine;
  {
    detail::HandOut hand_out(blocks.size());
    const bool report = job().rank == 0 && o.progress;
    if (report) o.progress(0, total);
    detail::step([&] {
      try {
        PairwiseOptions bo = o;
        std::uint64_t before = 0;
        // Rank 0: the job's pairs so far (blocks finished everywhere) plus its block's.
        // Polled every 0.1 s, this also drives the RMA progress on rank 0.
        bo.progress = [&](std::size_t done, std::size_t) {
          if (job().rank == 0) {
            if (done == 0) before = hand_out.done();
            if (report) o.progress(std::min<std::size_t>(before + done, total), total);
          }
        };
        while (const auto t = hand_out.next()) {
          const MatrixBlock& b = blocks[*t];
          Eigen::MatrixXd out(b.rows, b.cols);
          pairwise_block_into(s, thetas, b, out, bo);
          mine.emplace_back(*t, std::move(out));
          hand_out.add_done(b.pairs());
        }
      } catch (...) {
        hand_out.stop();
        throw;
      }
    });
    if (report) o.progress(total, total);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The pieces of the file this rank writes: each block's rows, and (off the
  // diagonal) its columns as the rows of the mirror block. Blocks are column-major.
  const MPI_Offset header = static_cast<MPI_Offset>(npy_header(n, n).size());
  auto offset = [&](Eigen::Index r, Eigen::Index c) {
    return header + (static_cast<MPI_Offset>(r) * n + c) * static_cast<MPI_Offset>(sizeof(double));
  };
  std::vector<Piece> pieces;
  for (const auto& [t, m] : mine) {
    const MatrixBlock& b = blocks[t];
    for (Eigen::Index i = 0; i < b.rows; ++i) pieces.push_back({offset(b.row0 + i, b.col0), &m(i, 0), m.rows(), b.cols});
    if (b.row0 != b.col0)
      for (Eigen::Index j = 0; j < b.cols; ++j) pieces.push_back({offset(b.col0 + j, b.row0), &m(0, j), 1, b.rows});
  }
  std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.at < b.at; });

  // Write: one temporary, named by rank 0 and registered there, so that the CLI's
  // signal handler removes it (mpirun sends SIGTERM to the others when one dies).
  std::string tmp = job().rank == 0 ? temporary_beside(path) : std::string();
  detail::broadcast(tmp, 0);
  auto remove_tmp = [&] {
    if (job().rank != 0) return;
    ::unlink(tmp.c_str());
    release_temporary(tmp);
  };
  MPI_File fh = MPI_FILE_NULL;
  int rc = MPI_File_open(MPI_COMM_WORLD, tmp.c_str(), MPI_MODE_CREATE | MPI_MODE_EXCL | MPI_MODE_WRONLY,
                         MPI_INFO_NULL, &fh);
  auto io_error = [&](int code) {
    return std::make_exception_ptr(InputError(path, 0, "cannot write: " + detail::error_text(code)));
  };
  try {
    detail::agree(rc == MPI_SUCCESS ? nullptr : io_error(rc));
  } catch (...) {
    // A file some ranks opened stays open (closing is collective); rank 0 removes it.
    remove_tmp();
    throw;
  }
  if (job().rank == 0) {
    const std::string h = npy_header(n, n);
    MPI_Status status;
    rc = MPI_File_write_at(fh, 0, h.data(), static_cast<int>(h.size()), MPI_CHAR, &status);
  }
  const int wc = write_pieces(fh, pieces);
  if (rc == MPI_SUCCESS) rc = wc;
  const int cc = MPI_File_close(&fh);
  if (rc == MPI_SUCCESS) rc = cc;
  mine.clear();
  try {
    detail::agree(rc == MPI_SUCCESS ? nullptr : io_error(rc));
    // Publish: every rank has written its rows.
    detail::step([&] {
      if (job().rank == 0 && std::rename(tmp.c_str(), path.c_str()) != 0)
        throw InputError(path, 0, std::string("cannot write: ") + std::strerror(errno));
    });
    if (job().rank == 0) release_temporary(tmp);
  } catch (...) {
    remove_tmp();
    throw;
  }
  return seconds;
}

}  // namespace posegeo::mpi
