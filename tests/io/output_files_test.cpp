// OutputFiles (output_files.hpp), the one way posegeo writes: outputs checked
// against inputs and each other by file identity, symlinks followed, character
// devices and FIFOs written through and never replaced, folders refused, every
// output published only when all are complete, temporaries removed on failure
// and by remove_temporary_files(), .npy streamed byte-identical to npy_bytes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "posegeo/core/error.hpp"
#include "posegeo/io/npy.hpp"
#include "posegeo/io/output_files.hpp"
#include "posegeo/io/text_file.hpp"
#include "run_process.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;

namespace posegeo {
namespace {

using test::slurp;

struct OutputFilesTest : test::ScratchDirTest {};

TEST_F(OutputFilesTest, AnOutputThatIsAnInputIsRefusedWhateverItsSpelling) {
  spit(p("in.amc"), "input");
  fs::create_directories(d / "sub");
  fs::create_hard_link(d / "in.amc", d / "hard.amc");
  fs::create_symlink(d / "in.amc", d / "link.amc");
  for (const std::string& out : {p("in.amc"), p("sub/../in.amc"), (d / "." / "in.amc").string(), p("hard.amc"),
                                 p("link.amc")}) {
    try {
      check_outputs({out}, {p("in.amc")});
      ADD_FAILURE() << out << " was accepted";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("is the input " + p("in.amc")), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(slurp(d / "in.amc"), "input");
  EXPECT_NO_THROW(check_outputs({p("out.npy")}, {p("in.amc"), p("missing.amc")}));
}

TEST_F(OutputFilesTest, TwoOutputsThatAreOneFileAreRefused) {
  fs::create_directories(d / "sub");
  EXPECT_THROW(check_outputs({p("D.npy"), p("D.npy")}), UsageError);  // new files: by canonical path
  EXPECT_THROW(check_outputs({p("D.npy"), p("sub/../D.npy")}), UsageError);
  EXPECT_THROW(check_outputs({p("D.npy"), (d / "." / "D.npy").string()}), UsageError);
  spit(p("old.npy"), "x");
  fs::create_symlink(d / "old.npy", d / "alias.npy");
  EXPECT_THROW(check_outputs({p("old.npy"), p("alias.npy")}), UsageError);
  EXPECT_NO_THROW(check_outputs({p("a.npy"), p("b.tsv")}));
  // Write-through files replace nothing: several outputs may go there.
  EXPECT_NO_THROW(check_outputs({"/dev/null", "/dev/null"}));
}

TEST_F(OutputFilesTest, FoldersAndMissingFoldersAreRefusedBeforeAnyWork) {
  fs::create_directories(d / "dir");
  EXPECT_THROW(resolve_output(p("dir")), UsageError);
  EXPECT_THROW(resolve_output(p("dir/")), UsageError);
  EXPECT_THROW(resolve_output(p("nowhere/D.npy")), UsageError);
  EXPECT_THROW(resolve_output(""), UsageError);
  fs::create_symlink(d / "missing", d / "dangling");
  EXPECT_THROW(resolve_output(p("dangling")), UsageError);
  EXPECT_FALSE(resolve_output(p("new.npy")).write_through);
}

TEST_F(OutputFilesTest, ASymlinkIsFollowedAndStaysALink) {
  spit(p("target.tsv"), "old");
  ::chmod(p("target.tsv").c_str(), 0640);
  fs::create_symlink("target.tsv", d / "link.tsv");
  write_file_atomic(p("link.tsv"), "new");
  EXPECT_TRUE(fs::is_symlink(d / "link.tsv"));
  EXPECT_EQ(slurp(d / "target.tsv"), "new");
  struct stat st {};
  ASSERT_EQ(::stat(p("target.tsv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);  // the replaced file's permissions stay
  EXPECT_EQ(names(), (std::vector<std::string>{"link.tsv", "target.tsv"}));
}

TEST_F(OutputFilesTest, CharacterDevicesAreWrittenThroughNeverReplaced) {
  ASSERT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(resolve_output("/dev/null").write_through);
  write_file_atomic("/dev/null", "discarded");
  write_npy("/dev/null", Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>::Ones(3, 3));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  // A symlink to a device writes through it too.
  fs::create_symlink("/dev/null", d / "null_link");
  EXPECT_TRUE(resolve_output(p("null_link")).write_through);
  write_file_atomic(p("null_link"), "discarded");
  EXPECT_TRUE(fs::is_symlink(d / "null_link"));
}

TEST_F(OutputFilesTest, AFifoIsWrittenThrough) {
  ASSERT_EQ(::mkfifo(p("pipe").c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = slurp(d / "pipe"); });
  write_file_atomic(p("pipe"), "through the pipe\n");
  reader.join();
  EXPECT_EQ(got, "through the pipe\n");
  EXPECT_TRUE(fs::is_fifo(d / "pipe"));
}

TEST_F(OutputFilesTest, SocketsAreRefused) {
  // A block device is not at hand unprivileged; a socket is the same rule.
  const std::string s = p("sock");
  ASSERT_EQ(std::system(("/usr/bin/python3 -c \"import socket; socket.socket(socket.AF_UNIX).bind('" + s + "')\"").c_str()), 0);
  ASSERT_TRUE(fs::is_socket(s));
  EXPECT_THROW(resolve_output(s), UsageError);
}

TEST_F(OutputFilesTest, AFailingOutputLeavesEveryOtherOutputAsItWas) {
  spit(p("D.npy"), "old matrix");
  spit(p("rows.tsv"), "old rows");
  {
    OutputFiles out;
    out.write(out.open(p("D.npy")), std::string(1 << 20, 'x'));
    out.write(out.open(p("rows.tsv")), "new rows");
    const std::size_t full = out.open("/dev/full");  // every write fails: ENOSPC
    try {
      out.write(full, "labels");
      ADD_FAILURE() << "writing /dev/full succeeded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "/dev/full");
      EXPECT_NE(e.message().find("No space left"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(slurp(d / "D.npy"), "old matrix");
  EXPECT_EQ(slurp(d / "rows.tsv"), "old rows");
  EXPECT_EQ(names(), (std::vector<std::string>{"D.npy", "rows.tsv"}));  // no temporary left
}

TEST_F(OutputFilesTest, NothingIsPublishedUntilPublish) {
  OutputFiles out;
  const std::size_t a = out.open(p("a.tsv")), b = out.open(p("b.tsv"));
  out.write(a, "A");
  out.write(b, "B");
  EXPECT_FALSE(fs::exists(d / "a.tsv"));
  EXPECT_FALSE(fs::exists(d / "b.tsv"));
  EXPECT_EQ(names().size(), 2u);  // the two temporaries
  out.publish();
  EXPECT_EQ(slurp(d / "a.tsv"), "A");
  EXPECT_EQ(slurp(d / "b.tsv"), "B");
  EXPECT_EQ(names(), (std::vector<std::string>{"a.tsv", "b.tsv"}));
}

TEST_F(OutputFilesTest, AFolderThatAppearsMeanwhileIsNotReplaced) {
  OutputFiles out;
  out.write(out.open(p("D.npy")), "data");
  fs::create_directories(d / "D.npy");
  EXPECT_THROW(out.publish(), InputError);
  EXPECT_TRUE(fs::is_directory(d / "D.npy"));
  EXPECT_EQ(names(), (std::vector<std::string>{"D.npy"}));
}

TEST_F(OutputFilesTest, RemoveTemporaryFilesDeletesTheLiveOnes) {
  OutputFiles out;
  out.write(out.open(p("D.npy")), "partial");
  ASSERT_EQ(names().size(), 1u);
  remove_temporary_files();  // what the CLI's signal handler calls
  EXPECT_TRUE(names().empty());
}

TEST_F(OutputFilesTest, StreamedNpyIsTheBytesOfNpyBytes) {
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using RowMatrixI = Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrix m(5, 7);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 7; ++c) m(r, c) = r * 0.1 - c * 3.25;
  RowMatrixI k = (m.array() * 100).cast<std::int64_t>();
  OutputFiles out;
  write_npy(out, out.open(p("m.npy")), m);
  write_npy(out, out.open(p("s.npy")), m.block(1, 2, 3, 4));  // an outer stride: row by row
  write_npy(out, out.open(p("k.npy")), k);
  write_npy(out, out.open(p("e.npy")), RowMatrix(0, 3));
  out.publish();
  EXPECT_EQ(slurp(d / "m.npy"), npy_bytes(m));
  EXPECT_EQ(slurp(d / "s.npy"), npy_bytes(RowMatrix(m.block(1, 2, 3, 4))));
  EXPECT_EQ(slurp(d / "k.npy"), npy_bytes(k));
  EXPECT_EQ(slurp(d / "e.npy"), npy_bytes(RowMatrix(0, 3)));
}

}  // namespace
}  // namespace posegeo

namespace posegeo {
namespace {

// A legal name of 250 bytes (or 125 two-byte characters): its temporary's name
// still fits in a folder entry (255 bytes), holds ".tmp." and starts with the
// final name cut at a character's start; remove_temporary_files() knows it.
TEST_F(OutputFilesTest, ATemporaryOfALongNameFitsInAFolderEntry) {
  std::string e_acute;
  for (int i = 0; i < 125; ++i) e_acute += "\xc3\xa9";
  for (const std::string& name : {std::string(250, 'n'), e_acute}) {
    OutputFiles out;
    out.write(out.open(p(name)), "data");
    std::vector<std::string> now = names();
    ASSERT_EQ(now.size(), 1u);
    const std::string tmp = now[0];
    EXPECT_LE(tmp.size(), 255u);
    const std::size_t at = tmp.find(".tmp.");
    ASSERT_NE(at, std::string::npos) << tmp;
    EXPECT_GT(at, 200u);
    EXPECT_EQ(name.compare(0, at, tmp, 0, at), 0) << tmp;
    EXPECT_NE(static_cast<unsigned char>(name[at]) & 0xC0, 0x80) << "cut inside a character";
    if (name == e_acute) {
      remove_temporary_files();  // as the signal handler does
      EXPECT_TRUE(names().empty());
      continue;
    }
    out.publish();
    EXPECT_EQ(names(), std::vector<std::string>{name});
    EXPECT_EQ(slurp(d / name), "data");
    fs::remove(d / name);
  }
}

}  // namespace
}  // namespace posegeo
