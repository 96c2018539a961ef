// The file boundary (io/atomic_file.hpp, io/read_file.hpp): atomic writes through unique temporaries that
// never follow a planted link, failed writes that leave nothing behind, and readers that refuse FIFOs,
// devices, oversized files and paths with a NUL byte before reading anything.
#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <mcmotion/io/atomic_file.hpp>
#include <mcmotion/io/read_file.hpp>
#include <mcmotion/multibody/mjcf.hpp>
#include <mcmotion/multibody/sample_models.hpp>
#include <mcmotion/multibody/urdf.hpp>
#include <thread>

#include "test_utils.hpp"

namespace mcmotion {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The entries of a folder whose names start with `prefix` (the temporaries of a target).
std::vector<std::string> entries(const std::string& dir, const std::string& prefix) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (std::string(e->d_name).rfind(prefix, 0) == 0) out.push_back(e->d_name);
    ::closedir(d);
  }
  return out;
}

/// A fresh scratch folder for one test.
std::string scratch(const std::string& name) {
  const std::string dir = testing::TempDir() + "mcmotion_io_" + name + "_" + std::to_string(::getpid());
  std::string cmd = "rm -rf '" + dir + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(::mkdir(dir.c_str(), 0755), 0);
  return dir;
}

TEST(AtomicFile, WritesWholeFilesAndLeavesNoTemporary) {
  const std::string dir = scratch("whole"), path = dir + "/out.txt";
  io::write_file_atomically(path, "first\n");
  io::write_file_atomically(path, "second\n");
  EXPECT_EQ(slurp(path), "second\n");
  EXPECT_EQ(entries(dir, "out.txt"), std::vector<std::string>{"out.txt"});  // no temporary left behind
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  EXPECT_THROW(io::write_file_atomically("/nonexistent_dir/x.txt", "x"), std::runtime_error);
}

// A write that fails half-way (here: the file size limit, as a full disk would) reports the file and the
// reason, keeps the previous file and leaves no temporary.
TEST(AtomicFile, FailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
  const std::string dir = scratch("fail"), path = dir + "/out.txt";
  io::write_file_atomically(path, "previous\n");
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    io::write_file_atomically(path, std::string(1 << 20, 'x'));
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_PRED2(test::contains, message, "File too large");
  EXPECT_PRED2(test::contains, message, path);
  EXPECT_EQ(slurp(path), "previous\n");
  EXPECT_EQ(entries(dir, "out.txt"), std::vector<std::string>{"out.txt"});
}

// Issue 32 item 12: a link planted at the old fixed temporary name (<file>.tmp) or at the target itself
// must not make the writer overwrite the file it points to.
TEST(AtomicFile, PlantedLinksAreNeverWrittenThrough) {
  const std::string dir = scratch("links"), victim = dir + "/victim.txt", path = dir + "/out.txt";
  io::write_file_atomically(victim, "precious\n");
  ASSERT_EQ(::symlink(victim.c_str(), (path + ".tmp").c_str()), 0);
  io::write_file_atomically(path, "result\n");
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_EQ(slurp(path), "result\n");
  const std::string link = dir + "/link.txt";
  ASSERT_EQ(::symlink(victim.c_str(), link.c_str()), 0);
  io::write_file_atomically(link, "replaced\n");  // the link is replaced by a file, the victim untouched
  struct stat st {};
  ASSERT_EQ(::lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISREG(st.st_mode));
  EXPECT_EQ(slurp(victim), "precious\n");
}

// Two writers of one file never share a temporary: the result is one of the two contents, whole.
TEST(AtomicFile, ConcurrentWritersOfOneFileDoNotMix) {
  const std::string dir = scratch("race"), path = dir + "/out.txt";
  const std::string a(200000, 'a'), b(300000, 'b');
  std::thread ta([&] {
    for (int k = 0; k < 50; ++k) io::write_file_atomically(path, a);
  });
  std::thread tb([&] {
    for (int k = 0; k < 50; ++k) io::write_file_atomically(path, b);
  });
  ta.join(), tb.join();
  const std::string s = slurp(path);
  EXPECT_TRUE(s == a || s == b) << s.size();
  EXPECT_EQ(entries(dir, "out.txt"), std::vector<std::string>{"out.txt"});
}

TEST(AtomicFile, NulInThePathIsRefusedBeforeAnythingIsWritten) {
  const std::string dir = scratch("nul");
  const std::string path = dir + "/a.txt" + std::string(1, '\0') + "b";
  EXPECT_THROW(io::write_file_atomically(path, "x"), std::invalid_argument);
  EXPECT_TRUE(entries(dir, "a.txt").empty());
  const Model m = sample_models::all_joints_tree(1, 2);
  EXPECT_THROW(urdf::save(m, path), std::invalid_argument);
  EXPECT_THROW(mjcf::save(m, path), std::invalid_argument);
  EXPECT_TRUE(entries(dir, "a.txt").empty());
}

TEST(ReadFile, RefusesWhatIsNotARegularFileBeforeReading) {
  const std::string dir = scratch("read");
  auto message = [](const std::string& path, std::int64_t cap = io::kMaxInputBytes) {
    try {
      io::read_regular_file(path, "thing", cap);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_PRED2(test::contains, message("/dev/zero"), "'/dev/zero' is not a regular file");
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_PRED2(test::contains, message(fifo), "is not a regular file");  // and returns at once, no writer
  EXPECT_PRED2(test::contains, message(dir), "is a folder");
  EXPECT_PRED2(test::contains, message(dir + "/missing"), "thing: cannot open");
  EXPECT_PRED2(test::contains, message(""), "the file name is empty");
  const std::string file = dir + "/f.txt";
  io::write_file_atomically(file, std::string(1000, 'x'));
  EXPECT_EQ(io::read_regular_file(file, "thing").size(), 1000u);
  EXPECT_PRED2(test::contains, message(file, 999), "is larger than 999 bytes");
  EXPECT_PRED2(test::contains, message(file + std::string(1, '\0') + "other"), "embedded NUL byte");
  // The URDF loader reads through it.
  try {
    urdf::load("/dev/zero");
    ADD_FAILURE() << "/dev/zero loaded";
  } catch (const std::invalid_argument& e) {
    EXPECT_PRED2(test::contains, e.what(), "urdf: '/dev/zero' is not a regular file");
  }
}

}  // namespace
}  // namespace mcmotion
