#pragma once
// One function per subcommand: each adds its options to the app and sets the
// callback that runs it. The callbacks throw posegeo::InputError / UsageError;
// main() turns those into messages and exit codes.
#include <CLI/CLI.hpp>

namespace posegeo::cli {

void add_info(CLI::App& app);
void add_fk(CLI::App& app);
void add_distance(CLI::App& app);
void add_geodesic(CLI::App& app);
void add_matrix(CLI::App& app);
void add_knn(CLI::App& app);
void add_reproduce(CLI::App& app);
void add_view(CLI::App& app);

}  // namespace posegeo::cli
