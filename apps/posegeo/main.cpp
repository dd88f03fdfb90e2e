// posegeo: distances between human poses (Hauberg & Pedersen, AMDO 2012).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <stdexcept>

#include "commands.hpp"
#include "common.hpp"
#include "posegeo/core/error.hpp"

namespace {
// One write per message: std::cerr writes each << at once, and under mpirun
// another process's banner could otherwise land inside the line.
void error_line(const std::string& text) { std::cerr << ("posegeo: " + text + "\n") << std::flush; }
}  // namespace

int main(int argc, char** argv) {
  posegeo::cli::install_signal_handlers();  // before any temporary file exists
  CLI::App app{"posegeo: distances between human poses that respect the skeleton"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "posegeo 0.1.0");
  posegeo::cli::add_info(app);
  posegeo::cli::add_fk(app);
  posegeo::cli::add_distance(app);
  posegeo::cli::add_geodesic(app);
  posegeo::cli::add_matrix(app);
  posegeo::cli::add_knn(app);
  posegeo::cli::add_reproduce(app);
  posegeo::cli::add_view(app);
  try {
    app.parse(argc, argv);
    std::cout.flush();
    // A table piped into `head`: its files are published, stdout's reader left early.
    if ((!std::cout || std::ferror(stdout)) && posegeo::cli::stdout_reader_gone()) posegeo::cli::end_as_by_sigpipe();
    if (!std::cout || std::ferror(stdout)) {
      std::cerr << "posegeo: cannot write to standard output\n";
      return 1;
    }
    return 0;
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const posegeo::InputError& e) {
    error_line(e.what());
    return 3;
  } catch (const std::invalid_argument& e) {  // UsageError and the library's argument checks
    error_line(e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "posegeo: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    error_line(std::string("internal error: ") + e.what());
    return 1;
  }
}
