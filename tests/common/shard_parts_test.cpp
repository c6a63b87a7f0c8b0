// The parts of a sharded run: they belong together when all but the shard agree, and make a whole
// run when every shard is there once; a merge that plans the run again refuses parts made from
// other inputs. Each refusal names the part.
#include "common/shard_parts.h"

#include <gtest/gtest.h>

#include "common/paths.h"
#include "tests/common/error_text.h"
#include "tests/common/temp_dir.h"

namespace set {
namespace {

namespace fs = std::filesystem;

class ShardParts : public ::testing::Test {
 protected:
  // A folder part (PART/part.json) for shards 0..2 of 3, or a file part (PART.json) for 3.
  fs::path part(int index, int count, nlohmann::json manifest = {{"command", "eval --suite paper"}, {"seed", 7}},
                bool folder = true) {
    const fs::path p =
        dir_.path / ("part-" + std::to_string(index) + "-" + std::to_string(next_++) + (folder ? "" : ".json"));
    if (folder) fs::create_directory(p);
    write_part_manifest(part_manifest_file(p), manifest, Shard{index, count}, project_root(),
                        {{"threads", 1}, {"wall_seconds", 2.5 + index}});
    return p;
  }
  static std::string refusal(const std::vector<fs::path>& parts) {
    return test::error_text<PartError>([&] { read_parts(parts); }, "accepted");
  }
  test::TempDir dir_;
  int next_ = 0;
};

TEST_F(ShardParts, AWholeRunComesBackInShardOrderWithWhatTheyShare) {
  const fs::path a = part(0, 3), b = part(1, 3), c = part(2, 3);
  const Parts parts = read_parts({c, a, b});
  EXPECT_EQ(parts.paths, (std::vector<fs::path>{a, b, c}));
  EXPECT_EQ(parts.command(), "eval --suite paper");
  EXPECT_EQ(parts.manifest["seed"], 7);
  EXPECT_FALSE(parts.manifest.contains("shard"));
  EXPECT_TRUE(parts.manifest.contains("commit"));
  ASSERT_EQ(parts.layouts.size(), 3u);
  EXPECT_EQ(parts.layouts[2]["wall_seconds"], 4.5);
  // A file part works the same way.
  EXPECT_EQ(read_parts({part(0, 1, {{"command", "eval --scenario"}}, false)}).command(), "eval --scenario");
}

TEST_F(ShardParts, AMissingDoubledOrForeignPartIsNamed) {
  const fs::path a = part(0, 3), b = part(1, 3), c = part(2, 3);
  EXPECT_EQ(refusal({a, c}), "shards missing: 1/3 (of " + a.string() + "'s run)");
  EXPECT_EQ(refusal({a, b, b, c}), b.string() + ": shard 1/3 is there twice (also " + b.string() + ")");
  const fs::path other_seed = part(1, 3, {{"command", "eval --suite paper"}, {"seed", 8}});
  EXPECT_EQ(refusal({a, other_seed, c}),
            other_seed.string() + ": from another run than " + a.string() + " (its seed differs)");
  const fs::path other_count = part(1, 4);
  EXPECT_EQ(refusal({a, other_count, c}),
            other_count.string() + ": from another run than " + a.string() + " (its shard count differs)");
  EXPECT_EQ(refusal({}), "no parts to merge");
}

TEST_F(ShardParts, WhatIsNoPartIsRefusedNamingIt) {
  const fs::path junk = dir_.write("junk.json", R"({"format": "set-inspector results 1"})");
  EXPECT_EQ(refusal({junk}), junk.string() + ": not a part (written by a command given --shard I/N)");
  const fs::path broken = dir_.write("broken.json", "{\"format\": ");
  EXPECT_NE(refusal({broken}).find(broken.string() + ": not valid JSON"), std::string::npos);
  const fs::path empty_folder = dir_.path / "empty";
  fs::create_directory(empty_folder);
  EXPECT_EQ(refusal({empty_folder}),
            empty_folder.string() + ": cannot read the part (" + (empty_folder / "part.json").string() + ")");
  const fs::path bad_index = dir_.write(
      "bad-index.json",
      R"({"format": "set-inspector results part 1", "manifest": {"command": "x", "shard": {"index": 5, "count": 2}}})");
  EXPECT_EQ(refusal({bad_index}), bad_index.string() + ": shard index out of range");
  const fs::path huge_count = dir_.write(
      "huge-count.json",
      R"({"format": "set-inspector results part 1", "manifest": {"command": "x", "shard": {"index": 0, "count": 2147483647}}})");
  EXPECT_EQ(refusal({huge_count}), huge_count.string() + ": shard count out of range")
      << "no list of 2^31 missing shards";
  const fs::path bad_layout = dir_.write(
      "bad-layout.json",
      R"({"format": "set-inspector results part 1", "layout": 3, "manifest": {"command": "x", "shard": {"index": 0, "count": 1}}})");
  EXPECT_EQ(refusal({bad_layout}), bad_layout.string() + ": not a part (written by a command given --shard I/N)");
  const fs::path number_format = dir_.write("number-format.json", R"({"format": 1, "manifest": {}})");
  EXPECT_EQ(refusal({number_format}), number_format.string() + ": not a part (written by a command given --shard I/N)");
}

TEST_F(ShardParts, ManyMissingShardsAreListedInShort) {
  const fs::path a = part(0, 20);
  EXPECT_EQ(refusal({a}), "shards missing: 1/20, 2/20, 3/20, 4/20, 5/20, 6/20, 7/20, 8/20, and 11 more (of " +
                              a.string() + "'s run)");
}

TEST_F(ShardParts, AMergeThatPlansAgainRefusesPartsMadeFromOtherInputs) {
  const nlohmann::json manifest = {{"command", "eval --suite paper"}, {"seed", 7}, {"weights", {{"a", "1"}}}};
  const fs::path a = part(0, 2, manifest), b = part(1, 2, manifest);
  const Parts parts = read_parts({a, b});
  EXPECT_NO_THROW(check_parts_made_here(parts, manifest, project_root()));
  nlohmann::json other_weights = manifest;
  other_weights["weights"]["a"] = "2";
  try {
    check_parts_made_here(parts, other_weights, project_root());
    ADD_FAILURE() << "other weights accepted";
  } catch (const PartError& e) {
    EXPECT_NE(std::string(e.what()).find(a.string() + " and its parts were made from other inputs than this merge has "
                                                      "(the manifests differ in 'weights'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace set
