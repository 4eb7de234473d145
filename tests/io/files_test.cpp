// Result files (io/files.hpp): atomic batches (all or nothing, no temporary left behind,
// rollback when a rename fails), CSV reading with located errors, 17-digit CSV writing.
#include "cdcr/io/files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cstdint>
#include <cmath>
#include <limits>
#include <cstring>
#include <random>
#include <sstream>

namespace cdcr {
namespace {
namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("files_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Names in `dir` (recursively) that look like our temporary files.
int temporaries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

TEST(Files, AtomicBatchWritesEveryFileAndCreatesFolders) {
  const fs::path d = freshDir("ok");
  io::writeFilesAtomically({{(d / "a.txt").string(), "alpha\n"}, {(d / "sub/deeper/b.csv").string(), "x\n1\n"}});
  EXPECT_EQ(slurp(d / "a.txt"), "alpha\n");
  EXPECT_EQ(slurp(d / "sub/deeper/b.csv"), "x\n1\n");
  EXPECT_EQ(temporaries(d), 0);
  // Rewriting replaces the content whole.
  io::writeFilesAtomically({{(d / "a.txt").string(), "beta"}});
  EXPECT_EQ(slurp(d / "a.txt"), "beta");
}

TEST(Files, FailedStagingWritesNothingAndLeavesNoTemporary) {
  const fs::path d = freshDir("staging");
  std::ofstream(d / "plain") << "a file, not a folder";
  EXPECT_THROW(io::writeFilesAtomically({{(d / "first.txt").string(), "1"}, {(d / "plain/second.txt").string(), "2"}}), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "first.txt"));  // staged, never renamed
  EXPECT_EQ(temporaries(d), 0);
}

TEST(Files, FailedRenameRollsBackTheBatch) {
  const fs::path d = freshDir("rename");
  fs::create_directories(d / "occupied/inside");  // a non-empty folder where a file should go
  EXPECT_THROW(io::writeFilesAtomically({{(d / "first.txt").string(), "1"}, {(d / "occupied").string(), "2"}}), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "first.txt"));  // renamed, then removed again
  EXPECT_TRUE(fs::is_directory(d / "occupied/inside"));
  EXPECT_EQ(temporaries(d), 0);
}

TEST(Files, CsvRoundTripsDoublesAndLocatesBadCells) {
  const fs::path d = freshDir("csv");
  Table t;
  t.names = {"t", "x"};
  t.values.resize(2, 2);
  t.values << 0.1, 1.0 / 3.0, 0.2, -2.5e-300;
  const std::string text = io::formatCsv(t);
  io::writeFilesAtomically({{(d / "t.csv").string(), text}});
  const io::CsvData back = io::readCsv((d / "t.csv").string());
  ASSERT_EQ(back.header, t.names);
  EXPECT_EQ(back.column("x"), 1);
  EXPECT_EQ(back.column("y"), -1);
  EXPECT_EQ(back.columns[1][0], 1.0 / 3.0);  // exact
  EXPECT_EQ(back.columns[1][1], -2.5e-300);
  EXPECT_EQ(text.substr(0, text.find('\n', 4) + 1), "t,x\n0.1,0.3333333333333333\n");  // the shortest exact forms
  // Any finite double, from random bit patterns (subnormals, huge, -0 included), reads back
  // bit for bit.
  std::mt19937_64 rng(7);
  Table r;
  r.names = {"a", "b", "c", "d"};
  r.values.resize(500, 4);
  for (Eigen::Index i = 0; i < r.values.size(); ++i) {
    double v;
    do {
      const std::uint64_t bits = rng();
      std::memcpy(&v, &bits, sizeof v);
    } while (!std::isfinite(v));
    r.values.data()[i] = v;
  }
  r.values(0, 0) = -0.0;
  r.values(0, 1) = 5e-324;
  r.values(0, 2) = std::numeric_limits<double>::max();
  io::writeFilesAtomically({{(d / "r.csv").string(), io::formatCsv(r)}});
  const io::CsvData rb = io::readCsv((d / "r.csv").string());
  for (Eigen::Index j = 0; j < 4; ++j)
    for (Eigen::Index i = 0; i < r.values.rows(); ++i) {
      const double a = r.values(i, j), b = rb.columns[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)];
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << i << "," << j << ": " << a << " read back as " << b;
    }
  auto error = [&](const std::string& name, const std::string& body) {
    std::ofstream((d / name).string()) << body;
    try {
      io::readCsv((d / name).string());
    } catch (const InvalidParameter& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error("ragged.csv", "t,x\n0,1\n1\n"), (d / "ragged.csv").string() + ":3: expected 2 values (as in the header), got 1");
  EXPECT_EQ(error("word.csv", "t,x\n# comment\n0,abc\n"), (d / "word.csv").string() + ":3: column x: 'abc' is not a finite number");
  EXPECT_EQ(error("inf.csv", "t,x\n0,inf\n"), (d / "inf.csv").string() + ":2: column x: 'inf' is not a finite number");
  EXPECT_EQ(error("empty.csv", "\n"), (d / "empty.csv").string() + ": empty CSV file (no header)");
  EXPECT_EQ(error("header.csv", "t,x\n"), (d / "header.csv").string() + ": CSV file has a header but no rows");
  EXPECT_THROW(io::readCsv((d / "nowhere.csv").string()), InvalidParameter);
}

}  // namespace
}  // namespace cdcr
