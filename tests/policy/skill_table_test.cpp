// The skill table: the built-in skills in their order, names both ways, the policy's slots.
// A skill registered from outside the library: tests/extending/ (the hop of docs/extending.md).
#include "engine/policy/skill_table.h"

#include <gtest/gtest.h>

#include "common/paths.h"
#include "engine/policy/policy.h"

namespace set {

TEST(SkillTable, TheBuiltInSkillsComeFirstInTheirOrder) {
  const std::vector<std::string> names = skill_names();
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 3),
            (std::vector<std::string>{"jump", "backflip", "sideflip"}));
  EXPECT_EQ(all_skills().front(), Skill::Jump);
  EXPECT_STREQ(skill_name(Skill::Backflip), "backflip");
  EXPECT_EQ(skill_entry(Skill::Sideflip).label, "Sideflip");
  EXPECT_EQ(skill_entry(Skill::Jump).key, "j");
  EXPECT_EQ(skill_entry(Skill::Backflip).config_file(), "configs/skills/backflip.json");
  EXPECT_FALSE(is_flip(Skill::Jump));
  EXPECT_TRUE(is_flip(Skill::Sideflip));
}

TEST(SkillTable, NamesGoBothWaysAndNoneIsNoSkill) {
  for (Skill s : all_skills()) EXPECT_EQ(skill_from_name(skill_name(s)), s) << skill_name(s);
  EXPECT_STREQ(skill_name(Skill::None), "none");
  EXPECT_STREQ(skill_name(Skill{}), "none");
  EXPECT_EQ(skill_from_name("none"), std::nullopt);
  EXPECT_EQ(skill_from_name("moonwalk"), std::nullopt);
  EXPECT_THROW(skill_entry(Skill::None), std::out_of_range);
  EXPECT_EQ(skill_choices().rfind("jump, backflip", 0), 0u) << skill_choices();
}

TEST(SkillTable, ThePolicyHasASlotForEverySkillItsConfigsGive) {
  const PolicyConfig config = load_policy_config(project_root());
  const Policy policy(config);
  for (Skill s : all_skills()) {
    const auto range = skill_entry(s).height_range(config);
    EXPECT_EQ(policy.skill_available(s), range.has_value()) << skill_name(s);
    EXPECT_EQ(policy.height_range(s), range.value_or(std::array<double, 2>{0, 0})) << skill_name(s);
  }
  EXPECT_TRUE(policy.skill_available(Skill::Jump));
  EXPECT_FALSE(policy.skill_available(Skill::None));
}

}  // namespace set
