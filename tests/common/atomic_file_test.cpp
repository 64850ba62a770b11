#include "common/atomic_file.h"

#include <filesystem>
#include <sstream>
#include <vector>

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

TEST(AtomicFile, CommitRenamesIntoPlace) {
  const std::string path = testing::MakeTempDir() + "/out.txt";
  ASSERT_TRUE(WriteFileAtomically(path, "hello").ok());
  EXPECT_EQ(testing::ReadFile(path), "hello");
  EXPECT_FALSE(std::filesystem::exists(TemporaryNameFor(path)));
}

TEST(AtomicFile, UncommittedLeavesNothing) {
  const std::string path = testing::MakeTempDir() + "/out.txt";
  {
    AtomicFile file(path);
    ASSERT_TRUE(file.is_open());
    file.stream() << "partial";
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(TemporaryNameFor(path)));
}

TEST(AtomicFile, UnwritableDirectoryReportsPath) {
  const Status s = WriteFileAtomically("/nonexistent_dir_xyz/out.txt", "x");
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(s.message(), ::testing::HasSubstr("/nonexistent_dir_xyz/out.txt"));
}

TEST(ParallelRowsOptions, DefaultOptionsAreValid) {
  std::string error;
  EXPECT_TRUE(ParallelRowsOptions().Check(&error)) << error;
  ParallelRowsOptions bad;
  bad.block_rows = 0;
  EXPECT_FALSE(bad.Check(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("block_rows"));
}

TEST(WriteRowsInParallel, SameBytesAsSerialAndPreparesEachRoundOnce) {
  auto row = [](size_t i) { return std::to_string(i) + "," + std::to_string(i * i % 977) + "\n"; };
  for (size_t rows : {size_t{0}, size_t{1}, size_t{999}, size_t{1000}, size_t{12345}}) {
    std::string expected;
    for (size_t i = 0; i < rows; ++i) expected += row(i);
    ParallelRowsOptions options;
    options.block_rows = 100;  // rounds of 400 rows, the last one partial
    options.blocks_per_round = 4;
    std::vector<std::pair<size_t, size_t>> rounds;
    std::vector<size_t> prepared(rows, 0);  // each row's round prepared before formatting
    std::ostringstream out;
    const Status st = WriteRowsInParallel(
        out, rows, options,
        [&](size_t first, size_t last) {
          rounds.emplace_back(first, last);
          for (size_t i = first; i < last; ++i) prepared[i] = rounds.size();
        },
        [&](size_t first, size_t last, std::string* text) {
          ASSERT_TRUE(text->empty());
          ASSERT_LE(last - first, options.block_rows);
          for (size_t i = first; i < last; ++i) {
            ASSERT_EQ(prepared[i], rounds.size()) << "row " << i << " formatted outside its round";
            *text += row(i);
          }
        });
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_EQ(out.str(), expected) << rows << " rows";
    ASSERT_EQ(rounds.size(), (rows + 399) / 400);
    for (size_t r = 0; r < rounds.size(); ++r) {
      EXPECT_EQ(rounds[r].first, 400 * r);
      EXPECT_EQ(rounds[r].second, std::min(rows, 400 * (r + 1)));
    }
  }
  std::ostringstream out;
  ParallelRowsOptions bad;
  bad.blocks_per_round = 0;
  EXPECT_EQ(WriteRowsInParallel(out, 10, bad, nullptr, [](size_t, size_t, std::string*) {}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace cadinspect
