// `set-inspector tune --method trajopt`: the flags it takes and the errors it gives before any
// rollout runs (a bad method, the reset policy, its flags without it, a checkpoint that is not there).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "app/cli.h"
#include "app/commands.h"
#include "tests/app/command_answer.h"

namespace set::cli {
namespace {

std::string tune_answer(const std::vector<std::string>& argv) { return answer_of("tune", argv); }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(TuneTrajopt, RefusesABadMethodTheResetPolicyAndItsFlagsWithoutIt) {
  EXPECT_TRUE(contains(tune_answer({"--skill", "sideflip", "--method", "ilqr"}), "unknown --method 'ilqr'"));
  EXPECT_TRUE(contains(tune_answer({"--skill", "recover", "--method", "trajopt"}), "optimizes a flip"));
  EXPECT_TRUE(contains(tune_answer({"--skill", "sideflip", "--knots", "8"}), "--knots has no effect"));
  EXPECT_TRUE(contains(tune_answer({"--skill", "sideflip", "--method", "trajopt", "--knots", "1"}), "--knots"));
  EXPECT_TRUE(contains(tune_answer({"--skill", "backflip", "--method", "trajopt", "--from", "/nonexistent/plan.json"}),
                       "no start plan at /nonexistent/plan.json"));
}

TEST(TuneTrajopt, ResumeWithoutItsCheckpointNamesTheFile) {
  const auto missing = std::filesystem::temp_directory_path() / "set_trajopt_missing.checkpoint.json";
  std::filesystem::remove(missing);
  const std::string answer =
      tune_answer({"--skill", "sideflip", "--method", "trajopt", "--resume", "--checkpoint", missing.string()});
  EXPECT_TRUE(contains(answer, "set_trajopt_missing.checkpoint.json")) << answer;
  EXPECT_TRUE(contains(answer, "no checkpoint to resume from")) << answer;
}

}  // namespace
}  // namespace set::cli
