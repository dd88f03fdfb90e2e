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
  EXPECT_GT(r.peak_kib, 0);
  EXPECT_LE(r.peak_kib, 64 * 1024 + slack_kib(d / "long.amc"));
  // Every other frame: 42 MiB, written, and the process stays within the limit while it writes.
  r = posegeo::test::run_measured(view + " --stride 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 50000);
  EXPECT_EQ(names(), (std::vector<std::string>{"long.amc", "m.html"}));
  EXPECT_LE(r.peak_kib, 64 * 1024 + slack_kib(d / "long.amc"));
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
