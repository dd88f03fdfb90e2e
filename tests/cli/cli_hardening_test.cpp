// The command line under crafted inputs and arguments (docs/limits.md): outputs
// that are inputs or each other refused, special files written through, every
// output published together, signals that leave no temporary, the one range
// check of numbers, the memory limit, non-finite results, CR-only files and
// 0-frame motions.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "run_process.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using posegeo::test::cli;
using posegeo::test::quote;
using posegeo::test::slurp;

namespace {

const std::string kData = POSEGEO_TEST_DATA;

struct CliHardening : posegeo::test::ScratchDirTest {
  std::string asf = quote(kData + "/mini.asf");
  // An AMC of `frames` frames on mini.asf (9 dofs), bone a's first angle ±(1 + f/100) degrees.
  void write_amc(const std::string& name, int frames) {
    std::string s = ":FULLY-SPECIFIED\n:DEGREES\n";
    for (int f = 1; f <= frames; ++f)
      s += std::to_string(f) + "\nroot 0 0 0 0 0 0\na " + std::to_string((f % 2 ? 1 : -1) * (1 + 0.01 * f)) +
           " 2 3\nb 4 5\nc 6\ne 7 8 9\n";
    spit(d / name, s);
  }
  std::string matrix(const std::string& motion, const std::string& rest) const {
    return "matrix --asf " + asf + " " + quote(motion) + " --metric angle " + rest;
  }
};

// ---------------------------------------------------------------- outputs

TEST_F(CliHardening, AnOutputThatIsAnInputOrAnotherOutputIsRefused) {
  write_amc("m.amc", 4);
  spit(d / "D.npy", "old");
  struct Case {
    std::string args, message;
  } cases[] = {
      {matrix(p("m.amc"), "--out " + quote(p("X.npy")) + " --labels " + quote(p("X.npy"))), "same file as the output"},
      {matrix(p("m.amc"), "--out " + quote(p("D.npy")) + " --labels " + quote((d / "." / "D.npy").string())),
       "same file as the output"},
      {matrix(p("m.amc"), "--out " + quote(p("D.npy")) + " --labels " + quote(p("m.amc"))), "is the input"},
      {"geodesic --asf " + asf + " " + quote(p("m.amc@0")) + " " + quote(p("m.amc@1")) + " --out " + quote(p("m.amc")),
       "is the input"},
      {"fk --asf " + asf + " " + quote(p("m.amc")) + " --out " + quote(kData + "/mini.asf"), "is the input"},
  };
  for (const auto& c : cases) {
    auto r = cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  EXPECT_EQ(slurp(d / "D.npy"), "old");
  EXPECT_EQ(names(), (std::vector<std::string>{"D.npy", "m.amc"}));
  // The skeleton found beside an AMC (no --asf) is an input too.
  fs::copy_file(kData + "/mini.asf", d / "7.asf");
  fs::copy_file(d / "m.amc", d / "7_01.amc");
  auto r = cli("fk " + quote(p("7_01.amc")) + " --out " + quote(p("7.asf")));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(slurp(d / "7.asf"), slurp(kData + "/mini.asf"));
}

TEST_F(CliHardening, DevicesAreWrittenThroughAndAFailedOutputPublishesNothing) {
  write_amc("m.amc", 4);
  auto r = cli(matrix(p("m.amc"), "--out " + quote(p("D.npy")) + " --labels /dev/null"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  const std::string fresh = slurp(d / "D.npy");
  EXPECT_EQ(fresh.size(), 128u + 4 * 4 * 8);
  // --labels on a full disk: the matrix, complete, is not published either.
  spit(d / "D.npy", "old");
  r = cli(matrix(p("m.amc"), "--out " + quote(p("D.npy")) + " --labels /dev/full"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("posegeo: /dev/full: cannot write: ", 0), 0u) << r.err;
  EXPECT_EQ(slurp(d / "D.npy"), "old");
  EXPECT_EQ(names(), (std::vector<std::string>{"D.npy", "m.amc"}));
  // A symlinked output: its target is replaced, the link stays.
  fs::create_symlink("D.npy", d / "link.npy");
  r = cli(matrix(p("m.amc"), "--out " + quote(p("link.npy"))));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(d / "link.npy"));
  EXPECT_EQ(slurp(d / "D.npy"), fresh);
}

// A signal while the matrix's temporary exists: the CLI is held there by
// --labels on a FIFO nobody reads (its open blocks), so the moment is exact.
TEST_F(CliHardening, SignalsRemoveTemporariesAndExitWith128PlusTheSignal) {
  write_amc("m.amc", 50);
  ASSERT_EQ(::mkfifo(p("labels.fifo").c_str(), 0600), 0);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(sig);
    spit(d / "D.npy", "old");
    const pid_t pid = ::fork();
    if (pid == 0) {
      // A background shell ignores SIGINT, and posegeo keeps an inherited SIG_IGN.
      for (int s : {SIGINT, SIGTERM, SIGHUP}) ::signal(s, SIG_DFL);
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      ::execl(POSEGEO_CLI, POSEGEO_CLI, "matrix", "--asf", (kData + "/mini.asf").c_str(), p("m.amc").c_str(),
              "--metric", "angle", "--threads", "1", "--out", p("D.npy").c_str(), "--labels",
              p("labels.fifo").c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    // Wait for the temporary (D.npy.tmp.*) to appear: 4 files in the folder.
    bool seen = false;
    for (int i = 0; i < 6000 && !seen; ++i) {
      seen = names().size() == 4;
      if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_TRUE(seen) << "no temporary appeared";
    ::kill(pid, sig);
    int status = 0;
    pid_t done = 0;
    for (int i = 0; i < 6000 && done == 0; ++i) {
      done = ::waitpid(pid, &status, WNOHANG);
      if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (done == 0) {  // not stopped by the signal: do not hang the suite
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      FAIL() << "posegeo did not stop on signal " << sig;
    }
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_EQ(slurp(d / "D.npy"), "old");
    EXPECT_EQ(names(), (std::vector<std::string>{"D.npy", "labels.fifo", "m.amc"}));
  }
}

// A reader that goes away and `ulimit -f`: a write fails, the command says why
// (exit 3) and leaves nothing; without posegeo's handling SIGPIPE / SIGXFSZ would
// kill it with its temporaries in place.
TEST_F(CliHardening, ABrokenPipeOrAFileTooLargeIsExit3AndLeavesNoTemporary) {
  write_amc("m.amc", 300);  // the matrix: 128 + 300 * 300 * 8 bytes, more than a pipe holds
  ASSERT_EQ(::mkfifo(p("D.fifo.npy").c_str(), 0600), 0);
  const std::string cmd = quote(POSEGEO_CLI) + " " +
                          matrix(p("m.amc"), "--threads 1 --out " + quote(p("D.fifo.npy")) + " --labels " + quote(p("L.tsv")));
  auto r = posegeo::test::spawn("timeout 30 head -c 10 " + quote(p("D.fifo.npy")) + " >/dev/null & exec " + cmd);
  EXPECT_EQ(r.signal, 0) << r.err;
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err, "posegeo: " + p("D.fifo.npy") + ": cannot write: Broken pipe\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"D.fifo.npy", "m.amc"}));
  // knn's first output a FIFO: its other two files are not published either.
  ASSERT_EQ(::mkfifo(p("k.indices.npy").c_str(), 0600), 0);
  r = posegeo::test::spawn("timeout 30 head -c 10 " + quote(p("k.indices.npy")) + " >/dev/null & exec " + quote(POSEGEO_CLI) +
                           " knn --asf " + asf + " " + quote(p("m.amc")) + " --metric angle --k 100 --threads 1 --out " +
                           quote(p("k")));
  EXPECT_EQ(r.signal, 0) << r.err;
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err, "posegeo: " + p("k.indices.npy") + ": cannot write: Broken pipe\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"D.fifo.npy", "k.indices.npy", "m.amc"}));
  // ulimit -f 64: 32 KiB per file, less than the matrix's 720 KB.
  spit(d / "D.npy", "old");
  r = posegeo::test::spawn("ulimit -f 64 && exec " + quote(POSEGEO_CLI) + " " +
                           matrix(p("m.amc"), "--out " + quote(p("D.npy")) + " --labels " + quote(p("L.tsv"))));
  EXPECT_EQ(r.signal, 0) << r.err;
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err, "posegeo: " + p("D.npy") + ": cannot write: File too large\n");
  EXPECT_EQ(slurp(d / "D.npy"), "old");
  EXPECT_EQ(names(), (std::vector<std::string>{"D.fifo.npy", "D.npy", "k.indices.npy", "m.amc"}));
}

// stdout into a reader that has gone (`| head`): posegeo ends quietly, as SIGPIPE
// ends Unix tools, once its files are published, and leaves no temporary.
TEST_F(CliHardening, StdoutWhoseReaderHasGoneEndsQuietlyAfterPublishing) {
  write_amc("m.amc", 300);
  auto r = posegeo::test::spawn("exec " + quote(POSEGEO_CLI) + " fk --asf " + asf + " " + quote(p("m.amc")), true);
  EXPECT_EQ(r.signal, SIGPIPE) << r.exit_code << r.err;
  EXPECT_EQ(r.err, "");
  r = posegeo::test::spawn("exec " + quote(POSEGEO_CLI) + " knn --asf " + asf + " " + quote(p("m.amc")) +
                               " --metric angle --k 3 --out " + quote(p("k")),
                           true);
  EXPECT_EQ(r.signal, SIGPIPE) << r.exit_code << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(names(), (std::vector<std::string>{"k.distances.npy", "k.indices.npy", "k.rows.tsv", "m.amc"}));
  EXPECT_EQ(fs::file_size(d / "k.indices.npy"), 128u + 300 * 3 * 8);
}

// A legal name of 250 bytes: its temporary's name still fits in a folder entry.
TEST_F(CliHardening, ALongOutputNameStillGetsATemporary) {
  write_amc("m.amc", 4);
  const std::string name = std::string(246, 'n') + ".npy", labels = std::string(240, 'l') + "\xc3\xa9\xc3\xa9.tsv";
  auto r = cli(matrix(p("m.amc"), "--out " + quote(p(name)) + " --labels " + quote(p(labels))));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(fs::file_size(d / name), 128u + 4 * 4 * 8);
  EXPECT_EQ(names(), (std::vector<std::string>{labels, "m.amc", name}));
  // ... and a signal while it exists removes it (the cut name is registered too).
  ASSERT_EQ(::mkfifo(p("L.fifo").c_str(), 0600), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGTERM, SIG_DFL);
    std::freopen("/dev/null", "w", stderr);
    ::execl(POSEGEO_CLI, POSEGEO_CLI, "matrix", "--asf", (kData + "/mini.asf").c_str(), p("m.amc").c_str(),
            "--metric", "angle", "--out", p(name).c_str(), "--labels", p("L.fifo").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  bool seen = false;  // the temporary: a fifth name, holding ".tmp."
  for (int i = 0; i < 6000 && !seen; ++i) {
    for (const std::string& n : names()) seen = seen || n.find(".tmp.") != std::string::npos;
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(seen);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGTERM);
  EXPECT_EQ(names(), (std::vector<std::string>{"L.fifo", labels, "m.amc", name}));
}

// ---------------------------------------------------------------- numbers

TEST_F(CliHardening, EveryNumberIsRangeCheckedOnce) {
  write_amc("m.amc", 5);
  const std::string out = "--out " + quote(p("D.npy"));
  struct Case {
    std::string args, message;
  } cases[] = {
      {matrix(p("m.amc"), "--fps 5.6e-08 --frames 1: " + out), "--fps 5.6e-08: must be between 0.001 and 1e+06"},
      {matrix(p("m.amc"), "--fps nan " + out), "--fps nan: must be between"},
      {matrix(p("m.amc"), "--fps 1e-300 " + out), "--fps 1e-300: must be between"},
      {matrix(p("m.amc"), "--source-fps inf " + out), "--source-fps inf: must be between"},
      {matrix(p("m.amc"), "--source-fps 4.9e-324 " + out), "--source-fps 5e-324: must be between"},
      {matrix(p("m.amc"), "--max-memory lots " + out), "--max-memory 'lots': expected a size"},
      {matrix(p("m.amc"), "--max-memory 0 " + out), "--max-memory '0': expected a size"},
      {"geodesic --asf " + asf + " --source-fps inf " + quote(p("m.amc@0")) + " " + quote(p("m.amc@1")) +
           " --out " + quote(p("g.bvh")),
       "--source-fps inf: must be between"},
  };
  for (const auto& c : cases) {
    auto r = cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  auto r = cli("matrix --asf " + asf + " " + quote(p("m.amc")) + " --metric angle --max-memory 1k " + out);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(names(), (std::vector<std::string>{"m.amc"}));
  // A stride past the end keeps the first frame (no int overflow).
  r = cli(matrix(p("m.amc"), "--stride 2147483647 --frames 1: --json " + out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["n"], 1);
}

// A size is a whole number of bytes or a number with a unit, spelt in decimal as
// files spell numbers; a number >= 0 is any finite one, however small.
TEST_F(CliHardening, SizesAndSmallNumbersAreCheckedWhateverTheirSpelling) {
  write_amc("m.amc", 5);
  const std::string out = "--out " + quote(p("D.npy"));
  for (const std::string size : {"''", "0x10", "0x1p30", "1.9", "1.9e0", "inf", "nan", "-1G", "1e30", "'8 G'", "8GiB",
                                 "0.0001K"}) {
    auto r = cli(matrix(p("m.amc"), "--max-memory " + size + " " + out));
    EXPECT_EQ(r.exit_code, 2) << size << "\n" << r.err;
    EXPECT_NE(r.err.find("expected a size: a whole number of bytes"), std::string::npos) << size << "\n" << r.err;
  }
  for (const std::string size : {"1500000", "1e9", "1.5e6", "64M", "1.5G", "64GB", "0.5k"}) {
    auto r = cli(matrix(p("m.amc"), "--max-memory " + size + " " + out));
    EXPECT_EQ(r.exit_code, size == "0.5k" ? 3 : 0) << size << "\n" << r.err;  // 512 bytes: too little for the frames
  }
  const std::string pair = quote(p("m.amc@0")) + " " + quote(p("m.amc@1"));
  auto r = cli("distance --asf " + asf + " " + pair + " --metric geodesic --max-seconds 1e-310 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["geodesic"]["status"], "time_limit");
  EXPECT_EQ(cli("distance --asf " + asf + " " + pair + " --metric geodesic --max-seconds 1e-400").exit_code, 0);
  for (const std::string bad : {"0x10", "1e999", "-1e-310", "''"}) {
    r = cli("distance --asf " + asf + " " + pair + " --metric geodesic --max-seconds " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.err;
    EXPECT_NE(r.err.find("must be a finite number >= 0"), std::string::npos) << bad << "\n" << r.err;
  }
}

TEST_F(CliHardening, TheMemoryLimitIsNamedWithHowToRaiseIt) {
  write_amc("m.amc", 100);  // frames: 100 * 15 values * 16 bytes = 24,000; matrix: 80,000 bytes
  const std::string out = "--out " + quote(p("D.npy"));
  auto r = cli(matrix(p("m.amc"), "--max-memory 50000 " + out));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("the 100 x 100 matrix needs 78.1 KiB, more than posegeo's memory limit of 48.8 KiB"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--max-memory SIZE or POSEGEO_MAX_MEMORY"), std::string::npos) << r.err;
  // The frames themselves, limited by the environment.
  r = posegeo::test::run("POSEGEO_MAX_MEMORY=20000 " + quote(POSEGEO_CLI) + " " + matrix(p("m.amc"), out));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("posegeo: " + p("m.amc") + ":", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("more than posegeo's memory limit of 19.5 KiB"), std::string::npos) << r.err;
  // The option wins over the environment.
  r = posegeo::test::run("POSEGEO_MAX_MEMORY=20000 " + quote(POSEGEO_CLI) + " " +
                         matrix(p("m.amc"), "--max-memory 1M " + out));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(fs::file_size(d / "D.npy"), 128u + 100 * 100 * 8);
}

// ---------------------------------------------------------------- the viewer

// The scene data a page embeds (its <script id="posegeo-data">).
nlohmann::json page_data(const fs::path& page) {
  const std::string text = slurp(page), open = "id=\"posegeo-data\">";
  const std::size_t at = text.find(open), end = text.find("</script>", at);
  if (at == std::string::npos || end == std::string::npos) return nullptr;
  return nlohmann::json::parse(text.substr(at + open.size(), end - at - open.size()));
}

// The peak memory a limit test allows beyond the limit: the process itself (its code and
// libraries, about 10 MiB) and the AMC's text, which is read whole and counted by no limit.
long slack_kib(const fs::path& amc) { return 16 * 1024 + static_cast<long>(fs::file_size(amc) / 1024); }

TEST_F(CliHardening, AViewPageIsCountedAgainstTheMemoryLimitBeforeItIsBuilt) {
  // mini.asf: 6 joints. Frames: 100,000 x 15 values x 16 bytes = 22.9 MiB, within 64 MiB;
  // the page: 100,000 x 18 coordinates x 49 bytes (view.hpp) = 84.1 MiB, past it.
  write_amc("long.amc", 100000);
  const std::string view = quote(POSEGEO_CLI) + " view motion --asf " + asf + " " + quote(p("long.amc")) +
                           " --max-memory 64M --out " + quote(p("m.html"));
  auto r = posegeo::test::run_measured(view);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err, "posegeo: " + p("long.amc") +
                       ": the page of 100000 frames needs 84.1 MiB, more than posegeo's memory limit of 64 MiB (3/4 of "
                       "the available memory by default; raise it with --max-memory SIZE or POSEGEO_MAX_MEMORY=SIZE, "
                       "e.g. 64G) or keep fewer frames with --stride K\n");
  EXPECT_EQ(names(), (std::vector<std::string>{"long.amc"}));  // no page, no temporary
  if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_GT(r.peak_kib, 0);
  if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_LE(r.peak_kib, 64 * 1024 + slack_kib(d / "long.amc"));
  // Every other frame: 42 MiB, written, and the process stays within the limit while it writes.
  r = posegeo::test::run_measured(view + " --stride 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 50000);
  EXPECT_EQ(names(), (std::vector<std::string>{"long.amc", "m.html"}));
  if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_LE(r.peak_kib, 64 * 1024 + slack_kib(d / "long.amc"));
  const auto data = page_data(d / "m.html");
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["actors"][0]["frames"], 50000);
  EXPECT_EQ(data["actors"][0]["positions"].size(), 50000u * 18);
}

TEST_F(CliHardening, ViewEmbeddingCountsTheMatrixThatMatrixRefuses) {
  write_amc("m.amc", 400);
  auto r = cli(matrix(p("m.amc"), "--max-memory 1M --out " + quote(p("D.npy"))));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("the 400 x 400 matrix needs 1.22 MiB, more than posegeo's memory limit of 1 MiB"),
            std::string::npos)
      << r.err;
  // 3 x 8 x 400^2 (the matrix and MDS's two copies) + 400 x 18 x 49 (the poses) = 4,192,800 bytes.
  const std::string view = "view embedding --asf " + asf + " " + quote(p("m.amc")) + " --metric angle --stride 1 ";
  r = cli(view + "--max-memory 1M --out " + quote(p("e.html")));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("posegeo: " + p("m.amc") +
                            ": the embedding of 400 frames (a 400 x 400 matrix and its MDS) needs 4 MiB, more than "
                            "posegeo's memory limit of 1 MiB",
                        0),
            0u)
      << r.err;
  EXPECT_NE(r.err.find("or keep fewer frames with --fps F or --stride K"), std::string::npos) << r.err;
  EXPECT_EQ(names(), (std::vector<std::string>{"m.amc"}));
  r = cli(view + "--max-memory 4200000 --json --out " + quote(p("e.html")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["points"], 400);
}

TEST_F(CliHardening, AViewStridePastTheEndKeepsTheFirstFrame) {
  write_amc("m.amc", 20);
  auto fk = cli("fk --asf " + asf + " " + quote(p("m.amc")) + " --frames 0 --global --json");
  ASSERT_EQ(fk.exit_code, 0) << fk.err;
  const auto fk_json = nlohmann::json::parse(fk.out);
  std::vector<double> first;
  for (const auto& joint : fk_json["frames"][0]["positions"])
    for (const auto& x : joint) first.push_back(x.get<double>());
  ASSERT_EQ(first.size(), 18u);
  for (const std::string stride : {"2147483647", "9223372036854775807"}) {
    auto r = cli("view motion --asf " + asf + " " + quote(p("m.amc")) + " --stride " + stride + " --json --out " +
                 quote(p("m.html")));
    ASSERT_EQ(r.exit_code, 0) << stride << "\n" << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 1) << stride;
    const auto data = page_data(d / "m.html");
    ASSERT_TRUE(data.is_object());
    EXPECT_EQ(data["actors"][0]["frames"], 1) << stride;
    ASSERT_EQ(data["actors"][0]["positions"].size(), 18u) << stride;
    for (std::size_t i = 0; i < 18; ++i)
      EXPECT_NEAR(data["actors"][0]["positions"][i].get<double>(), first[i], 1e-6) << stride << " coordinate " << i;
  }
}

// Inputs that never end stop at once (binary) or at the memory limit (text), and
// what a reader holds while it reads and parses stays within the limit. Peak
// memory is asserted as the limit plus 24 MiB of slack (the executable, its
// libraries, the OpenMP runtime: about 10 MiB), wall time under 2 s as a bound on
// a hang, not a benchmark.
TEST_F(CliHardening, InputsThatNeverEndStopAtTheLimit) {
  constexpr long kSlackKiB = 24 << 10, kLimitKiB = 64 << 10;
  for (const std::string name : {"z.amc", "z.bvh", "z.asf"}) {  // (z.amc first: a z.asf beside it would be its own)
    fs::create_symlink("/dev/zero", d / name);
    const std::string args = name == "z.amc" ? "--asf " + asf + " " + quote(p(name)) : quote(p(name));
    auto r = posegeo::test::spawn("exec " + quote(POSEGEO_CLI) + " info " + args + " --max-memory 64M");
    EXPECT_EQ(r.exit_code, 3) << name << r.err;
    EXPECT_EQ(r.err, "posegeo: " + p(name) + ":1: not a text file (byte 0x00)\n");
    EXPECT_LT(r.seconds, 2.0) << name;
    if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_LT(r.max_rss_kib, kLimitKiB + kSlackKiB) << name;
  }
  // A FIFO fed by `yes`: text for ever, refused once the read would pass 64 MiB.
  ASSERT_EQ(::mkfifo(p("y.bvh").c_str(), 0600), 0);
  auto r = posegeo::test::spawn("timeout 30 yes > " + quote(p("y.bvh")) + " & exec " + quote(POSEGEO_CLI) + " info " +
                                quote(p("y.bvh")) + " --max-memory 64M");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("posegeo: " + p("y.bvh") + ": reading more than 32 MiB needs 96 MiB, more than posegeo's "
                        "memory limit of 64 MiB",
                        0),
            0u)
      << r.err;
  if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_LT(r.max_rss_kib, kLimitKiB + kSlackKiB);
  EXPECT_EQ(names(), (std::vector<std::string>{"y.bvh", "z.amc", "z.asf", "z.bvh"}));
}

TEST_F(CliHardening, AGzippedMotionCountsItsTextAgainstTheLimit) {
  constexpr long kSlackKiB = 24 << 10, kLimitKiB = 64 << 10;
  // 270,000 frames of mini.asf (15 values): 13 MB of text, 0.7 MB gzipped; its
  // values (twice, 8 bytes each, with the frame numbers) and text pass 64 MiB.
  for (const int frames : {270000, 100000}) {
    SCOPED_TRACE(frames);
    write_amc("big.amc", frames);
    ASSERT_EQ(posegeo::test::run("gzip -f -1 " + quote(p("big.amc"))).exit_code, 0);
    auto r = posegeo::test::spawn("exec " + quote(POSEGEO_CLI) + " info --json --asf " + asf + " " +
                                  quote(p("big.amc.gz")) + " --max-memory 64M");
    if (frames == 270000) {
      EXPECT_EQ(r.exit_code, 3) << r.err;
      EXPECT_EQ(r.err.rfind("posegeo: " + p("big.amc.gz") + ":", 0), 0u) << r.err;
      EXPECT_NE(r.err.find("more than posegeo's memory limit of 64 MiB"), std::string::npos) << r.err;
    } else {
      EXPECT_EQ(r.exit_code, 0) << r.err;
    }
    if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_LT(r.max_rss_kib, kLimitKiB + kSlackKiB);
  }
}

// fk holds the positions and their text (and --json's tree) besides the motion:
// counted before they are made, the text never regrown nor copied to be written.
TEST_F(CliHardening, FkCountsItsPositionsAndTheirText) {
  constexpr long kSlackKiB = 24 << 10, kLimitKiB = 64 << 10;
  write_amc("m.amc", 100000);  // 6 joints: 1.8 million numbers, 31 MB of CSV
  const std::string fk = "exec " + quote(POSEGEO_CLI) + " fk --asf " + asf + " " + quote(p("m.amc")) +
                         " --max-memory 64M --out " + quote(p("F.csv"));
  auto r = posegeo::test::spawn(fk);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_LT(r.max_rss_kib, kLimitKiB + kSlackKiB);  // was 148 MiB
  const std::string csv = slurp(d / "F.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 100001);
  r = posegeo::test::spawn(fk + " --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("posegeo: " + p("m.amc") + ": the positions of 100000 frames needs ", 0), 0u) << r.err;
  if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_LT(r.max_rss_kib, kLimitKiB + kSlackKiB);  // was 208 MiB
  EXPECT_EQ(names(), (std::vector<std::string>{"F.csv", "m.amc"}));
}

TEST_F(CliHardening, KnnChecksKAgainstTheRowsBeforeAllocating) {
  write_amc("m.amc", 20);
  auto r = posegeo::test::spawn("exec " + quote(POSEGEO_CLI) + " knn --asf " + asf + " " + quote(p("m.amc")) +
                                " --metric angle --k 100000000 --out " + quote(p("k")));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "posegeo: knn: k = 100000000 but the database has only 19 candidate rows\n");
  if (posegeo::test::kPeakMemoryIsMeaningful) EXPECT_LT(r.max_rss_kib, 64 << 10);  // queries x k results would be 32 GB
  // A k within the rows whose results pass the memory limit: refused before the search.
  write_amc("m.amc", 2000);
  r = posegeo::test::spawn("exec " + quote(POSEGEO_CLI) + " knn --asf " + asf + " " + quote(p("m.amc")) +
                           " --metric angle --k 1999 --max-memory 16M --out " + quote(p("k")));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("the 2000 x 1999 result needs"), std::string::npos) << r.err;
  EXPECT_EQ(names(), (std::vector<std::string>{"m.amc"}));
}

// A BVH chain of `joints` joints with 3 rotations each (3·joints dofs, plus the
// root's position and an End Site), two frames: all angles 0, then all 1 degree. The
// root moves (z 0, then 1), so it is the root by conventions.md's rule (a still top
// joint would be the frame of its one child instead).
std::string bvh_chain(int joints) {
  std::string t = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n";
  for (int i = 0; i < joints; ++i)
    t += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  t += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int i = 0; i <= joints; ++i) t += "}\n";
  t += "MOTION\nFrames: 2\nFrame Time: 0.01\n";
  for (int f = 0; f < 2; ++f) {
    t += f == 0 ? "0 0 0" : "0 0 1";
    for (int k = 0; k < 3 * joints; ++k) t += f == 0 ? " 0" : " 1";
    t += "\n";
  }
  return t;
}

TEST_F(CliHardening, AGeodesicTooLargeForTheMemoryLimitIsRefusedBeforeTheSolve) {
  // 300 joints: 900 dofs, 302 joints (End Site).
  const std::string t = bvh_chain(300);
  spit(d / "chain.bvh", t);
  // 8 bytes x ((10 + 1) x 906 x 900 + 5 x 9 x 900^2) = 346.5 MiB.
  auto r = cli("distance " + quote(p("chain.bvh@0")) + " " + quote(p("chain.bvh@1")) +
               " --metric geodesic --max-memory 100M --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err, "posegeo: " + p("chain.bvh") +
                       ": the geodesic of 10 segments on 900 dofs needs 347 MiB, more than posegeo's memory limit of "
                       "100 MiB (3/4 of the available memory by default; raise it with --max-memory SIZE or "
                       "POSEGEO_MAX_MEMORY=SIZE, e.g. 64G)\n");
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(CliHardening, AGeodesicThatCouldRunForMinutesIsRefusedUnlessTimeLimited) {
  // 150 joints, 450 dofs: one step bounds at 2(N+1)·m·d² + (N−1)·d³ = 2.8e9 flops
  // (m = 3·152 coordinates), 500 steps 1.4e12 > 1e12: refused, naming the file.
  spit(d / "chain.bvh", bvh_chain(150));
  const std::string pair = quote(p("chain.bvh@0")) + " " + quote(p("chain.bvh@1"));
  auto r = cli("distance " + pair + " --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("posegeo: " + p("chain.bvh") + ": the geodesic of 10 segments on 450 dofs could take 1.4e+12 flops", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("--max-seconds"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // With a time limit it runs, stops at the limit, and keeps the promise of never
  // more energy than the straight line.
  r = cli("distance " + pair + " --metric geodesic --max-seconds 0.2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["geodesic"]["status"], "time_limit");
  EXPECT_LE(j["geodesic"]["energy"].get<double>(), j["geodesic"]["line_energy"].get<double>());
  EXPECT_EQ(cli("distance " + pair + " --max-seconds -1").exit_code, 2);
}

// ---------------------------------------------------------------- results

TEST_F(CliHardening, NonFiniteResultsAreErrorsNamingTheInput) {
  // Angles ±1e308 degrees: finite, but their difference's square overflows.
  spit(d / "huge.amc", ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\na 1e308 2 3\nb 4 5\nc 6\ne 7 8 9\n"
                       "2\nroot 0 0 0 0 0 0\na -1e308 2 3\nb 4 5\nc 6\ne 7 8 9\n");
  auto r = cli(matrix(p("huge.amc"), "--out " + quote(p("D.npy"))));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find(p("huge.amc")), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is not finite"), std::string::npos) << r.err;
  EXPECT_EQ(names(), (std::vector<std::string>{"huge.amc"}));
  r = cli("distance --asf " + asf + " " + quote(p("huge.amc@0")) + " " + quote(p("huge.amc@1")) +
          " --metric angle --json");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("the angle distance is not finite"), std::string::npos) << r.err;
  // A bone of length 1e308: positions overflow.
  std::string long_bone = slurp(kData + "/mini.asf");
  long_bone.replace(long_bone.find("length 3"), 8, "length 1.7e308");
  long_bone.replace(long_bone.find("length 2"), 8, "length 1.7e308");
  spit(d / "long.asf", long_bone);
  write_amc("m.amc", 2);
  r = cli("distance --asf " + quote(p("long.asf")) + " " + quote(p("m.amc@0")) + " " + quote(p("m.amc@1")) +
          " --metric position --json");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find(p("long.asf")), std::string::npos) << r.err;
}

// ---------------------------------------------------------------- files

TEST_F(CliHardening, CrOnlyFilesReadLikeTheirLfTwins) {
  auto lf = cli("info --asf " + asf + " " + quote(kData + "/mini.amc") + " --json");
  auto cr = cli("info --asf " + quote(kData + "/bad/cr_only.asf") + " " + quote(kData + "/bad/cr_only.amc") +
                " --json");
  ASSERT_EQ(cr.exit_code, 0) << cr.err;
  const auto a = nlohmann::json::parse(lf.out), b = nlohmann::json::parse(cr.out);
  EXPECT_EQ(b["motion"]["frames"], 3);
  EXPECT_EQ(a["motion"], b["motion"]);
  EXPECT_EQ(a["skeleton"], b["skeleton"]);
}

TEST_F(CliHardening, AZeroFrameMotionSaysSoNotFrames) {
  const std::string zero = kData + "/bad/zero_frames.amc";
  auto r = cli(matrix(zero, "--out " + quote(p("D.npy"))));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.err, "posegeo: " + zero + ": holds no frames: a matrix needs at least one\n");
  write_amc("m.amc", 3);
  r = cli(matrix(p("m.amc"), "--frames 1:1 --out " + quote(p("D.npy"))));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no frames selected: --frames, --fps or --stride"), std::string::npos) << r.err;
  EXPECT_EQ(names(), (std::vector<std::string>{"m.amc"}));
}

TEST_F(CliHardening, WhatPosegeoWritesItReadsBack) {
  write_amc("m.amc", 2);
  // The highest frame rate: its Frame Time (1e-6 s) is one posegeo reads.
  auto r = cli("geodesic --asf " + asf + " --source-fps 1000000 --segments 2 " + quote(p("m.amc@0")) + " " +
               quote(p("m.amc@1")) + " --out " + quote(p("g.bvh")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = cli("info " + quote(p("g.bvh")) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["motion"]["fps"].get<double>(), 1e6);
}

}  // namespace
