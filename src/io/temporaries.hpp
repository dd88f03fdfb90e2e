#pragma once
// The MPI driver's seam into the output rule (src/mpi; private: posegeo_internal).
#include <string>

namespace posegeo {

// For a writer outside OutputFiles (the MPI-IO matrix, src/mpi): a fresh
// temporary's name beside `final_path`, unique among processes, threads and
// reruns, registered (before it exists) so that remove_temporary_files() deletes
// it; release_temporary() once it has been renamed or removed.
std::string temporary_beside(const std::string& final_path);
void release_temporary(const std::string& tmp) noexcept;

}  // namespace posegeo
