// read_file (gzip by magic bytes) and write_file_atomic (all or nothing).
#include <gtest/gtest.h>
#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "posegeo/core/error.hpp"
#include "posegeo/io/text_file.hpp"
#include "posegeo/core/limits.hpp"
#include "io/text_scan.hpp"

namespace posegeo {
namespace {

std::string tmpdir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/text_file_test_" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str());
  return d;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const std::string& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  while (dirent* e = readdir(d))
    if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.push_back(e->d_name);
  closedir(d);
  return out;
}

TEST(ReadFile, PlainAndGzipGiveTheSameText) {
  const std::string d = tmpdir("gz");
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "line " + std::to_string(i) + "\r\n";
  spit(d + "/a.txt", text);
  ASSERT_EQ(std::system(("gzip -9 -n -c '" + d + "/a.txt' > '" + d + "/a.txt.gz'").c_str()), 0);
  // No .gz suffix needed: the magic bytes decide.
  ASSERT_EQ(std::system(("cp '" + d + "/a.txt.gz' '" + d + "/renamed.txt'").c_str()), 0);
  EXPECT_EQ(read_file(d + "/a.txt"), text);
  EXPECT_EQ(read_file(d + "/a.txt.gz"), text);
  EXPECT_EQ(read_file(d + "/renamed.txt"), text);
  // Concatenated gzip members are one stream (gzip -d does the same).
  ASSERT_EQ(std::system(("cat '" + d + "/a.txt.gz' '" + d + "/a.txt.gz' > '" + d + "/twice.gz'").c_str()), 0);
  EXPECT_EQ(read_file(d + "/twice.gz"), text + text);
  spit(d + "/empty", "");
  EXPECT_EQ(read_file(d + "/empty"), "");
}

TEST(ReadFile, BrokenGzipAndMissingFilesAreInputErrors) {
  const std::string d = tmpdir("broken");
  std::string text(100000, 'x');
  spit(d + "/a", text);
  ASSERT_EQ(std::system(("gzip -c '" + d + "/a' > '" + d + "/a.gz'").c_str()), 0);
  const std::string gz = slurp(d + "/a.gz");
  spit(d + "/cut.gz", gz.substr(0, gz.size() / 2));
  spit(d + "/header.gz", gz.substr(0, 2));
  std::string bad = gz;
  bad[12] = static_cast<char>(bad[12] ^ 0x55);
  bad[13] = static_cast<char>(bad[13] ^ 0x55);
  spit(d + "/bad.gz", bad);
  for (const char* f : {"/cut.gz", "/header.gz", "/bad.gz", "/missing", ""}) {
    const std::string p = d + f;
    try {
      read_file(p);
      ADD_FAILURE() << "no error for " << p;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p);
      EXPECT_EQ(e.line(), 0);
    }
  }
  try {
    read_file(d + "/cut.gz");
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "truncated gzip data");
  }
}

// What a reader holds counts against the memory limit as it reads, and a text
// file's binary bytes stop it at once: inputs that never end (/dev/zero, a FIFO
// fed by `yes`) end. Time under 2 s as a bound on a hang, not a benchmark.
TEST(ReadFile, InputsThatNeverEndStopAtTheLimit) {
  set_memory_limit(std::size_t{8} << 20);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    read_file("/dev/zero");
    ADD_FAILURE() << "/dev/zero read whole";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_EQ(e.message().rfind("reading more than 4 MiB needs 12 MiB, more than posegeo's memory limit of 8 MiB", 0),
              0u)
        << e.message();
  }
  try {
    read_text_file("/dev/zero");
    ADD_FAILURE() << "/dev/zero read as text";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero:1: not a text file (byte 0x00)");
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  // gzip: the inflated text counts (with the compressed bytes), and is checked as it comes.
  const std::string d = tmpdir("endless");
  spit(d + "/y", std::string(std::size_t{40} << 20, 'y'));
  std::string z = std::string(1000, 'x') + '\n' + std::string(std::size_t{40} << 20, '\0');
  spit(d + "/z", z);
  ASSERT_EQ(std::system(("gzip -1 '" + d + "/y' '" + d + "/z'").c_str()), 0);
  try {
    read_text_file(d + "/y.gz");
    ADD_FAILURE() << "40 MiB inflated under an 8 MiB limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), d + "/y.gz");
    EXPECT_NE(e.message().find("more than posegeo's memory limit of 8 MiB"), std::string::npos) << e.message();
    EXPECT_EQ(e.message().rfind("inflating ", 0), 0u) << e.message();
  }
  set_memory_limit(std::size_t{1} << 30);
  try {
    read_text_file(d + "/z.gz");
    ADD_FAILURE() << "binary gzip data read as text";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), d + "/z.gz:2: not a text file (byte 0x00)");
  }
  EXPECT_EQ(read_file(d + "/z.gz"), z);  // binary is fine where no text is expected
  set_memory_limit(0);
}

TEST(WriteFileAtomic, WritesReplacesAndLeavesNoTemporary) {
  const std::string d = tmpdir("write");
  write_file_atomic(d + "/out.txt", "first");
  EXPECT_EQ(slurp(d + "/out.txt"), "first");
  write_file_atomic(d + "/out.txt", std::string(1 << 20, 'z'));
  EXPECT_EQ(slurp(d + "/out.txt"), std::string(1 << 20, 'z'));
  write_file_atomic(d + "/out.txt", "");
  EXPECT_EQ(slurp(d + "/out.txt"), "");
  EXPECT_EQ(entries(d), std::vector<std::string>{"out.txt"});
}

TEST(WriteFileAtomic, FailuresNameThePathAndKeepTheOldFile) {
  const std::string d = tmpdir("fail");
  // Missing folder.
  try {
    write_file_atomic(d + "/no/such/dir/x.npy", "data");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), d + "/no/such/dir/x.npy");
  }
  // The target is a folder: rename fails, the folder and its content stay.
  ASSERT_EQ(::mkdir((d + "/sub").c_str(), 0755), 0);
  spit(d + "/sub/keep", "kept");
  EXPECT_THROW(write_file_atomic(d + "/sub", "data"), InputError);
  EXPECT_EQ(slurp(d + "/sub/keep"), "kept");
  // A write that fails half way (file size limit, in a child process) leaves
  // the old file whole and no temporary behind.
  spit(d + "/old.txt", "old contents");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      write_file_atomic(d + "/old.txt", std::string(1 << 20, 'n'));
    } catch (const InputError& e) {
      _exit(e.file() == d + "/old.txt" ? 0 : 2);
    }
    _exit(1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(slurp(d + "/old.txt"), "old contents");
  auto e = entries(d);
  std::sort(e.begin(), e.end());
  EXPECT_EQ(e, (std::vector<std::string>{"old.txt", "sub"}));
}

}  // namespace
}  // namespace posegeo

// Error messages quote input tokens; whatever their bytes, the quote is printable
// UTF-8 (Python turns messages into str), and a long token is cut between characters.
TEST(Quote, IsPrintableUtf8WhateverTheBytes) {
  using posegeo::scan::quote;
  EXPECT_EQ(quote("lfemur"), "'lfemur'");
  EXPECT_EQ(quote("f\xc3\xa9mur"), "'f\xc3\xa9mur'");            // é: valid UTF-8, kept
  EXPECT_EQ(quote("<f\x82"), "'<f?'");                             // stray continuation byte
  EXPECT_EQ(quote("a\xe2\x82"), "'a?" "?'");  // (split: "??'" is a trigraph)                          // truncated sequence
  EXPECT_EQ(quote("\xc0\xaf\xed\xa0\x80\xf5"), std::string("'") + std::string(6, '?') + "'");         // overlong, surrogate, > U+10FFFF
  EXPECT_EQ(quote("tab\there\x01"), "'tab?here?'");                // control bytes
  const std::string long_tok = std::string(39, 'x') + "\xc3\xa9" + "tail";
  EXPECT_EQ(quote(long_tok), "'" + std::string(39, 'x') + "\xc3\xa9...'");  // cut after the whole é
  EXPECT_EQ(quote(std::string(41, 'y')), "'" + std::string(40, 'y') + "...'");
}

// Every reader's messages go through InputError, which makes them printable UTF-8
// (fuzzing found bone names, keywords and BVH tokens quoted raw); the file name is kept.
TEST(Quote, InputErrorMessagesArePrintableUtf8) {
  const posegeo::InputError e("d\xe9j\xe0.asf", 3, "unknown bone '\xff\xfe' in :hierarchy\tnear 'f\xc3\xa9mur'\x01");
  EXPECT_EQ(e.message(), "unknown bone '?" "?' in :hierarchy\tnear 'f\xc3\xa9mur'?");
  EXPECT_EQ(e.file(), "d\xe9j\xe0.asf");
  EXPECT_EQ(std::string(e.what()), "d\xe9j\xe0.asf:3: " + e.message());
}
