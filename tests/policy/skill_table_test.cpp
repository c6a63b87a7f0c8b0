// The skill table: the built-in skills in their order, names both ways, and a skill registered
// from outside the library (a hop, defined here) that the policy loads, offers and runs.
#include "engine/policy/skill_table.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/config_reader.h"
#include "common/paths.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/policy/policy.h"
#include "engine/robot/episode.h"
#include "tests/common/temp_dir.h"

namespace set {

namespace {

// A test-only skill: holds the stand pose for `hold` s, then hands back to Locomotion.
struct HopConfig {
  std::array<double, 2> height_range{0.3, 0.35};
  double hold = 0.2;  // s
};

HopConfig load_hop_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<HopConfig>(file, [](ConfigReader& r, HopConfig& c) {
    r.read("height_range", c.height_range, 0.2, 1.0);
    r.read("hold", c.hold, 0.01, 1.0);
  });
}

class Hop : public SkillState {
 public:
  Hop(const PolicyConfig& policy, const HopConfig& config)
      : SkillState(config.height_range[0]), policy_(policy), config_(config) {}
  void enter(const RobotView& view) override { start(view); }
  JointTargets run(const PolicyTick& tick) override {
    track_heading(tick);
    clear_jump_signal_when_due(tick.estimate.h, tick.time_in_state);
    JointTargets t;
    for (int leg = 0; leg < kNumLegs; ++leg)
      for (int j = 0; j < 3; ++j) {
        t.q[3 * leg + j] = policy_.stand_pose[j];
        t.kp[3 * leg + j] = policy_.stand.joint_kp[j];
        t.kd[3 * leg + j] = policy_.stand.joint_kd[j];
      }
    return t;
  }
  std::optional<StateId> next(const PolicyTick& tick) const override {
    if (tick.time_in_state >= config_.hold) return StateId::Locomotion;
    return std::nullopt;
  }
  std::array<double, 2> height_range() const override { return config_.height_range; }
  bool masks_reset_trigger() const override { return false; }
  const char* phase_name() const override { return "hold"; }

 private:
  PolicyConfig policy_;
  HopConfig config_;
};

// Registered once per process, whichever test asks first.
Skill hop() {
  static const Skill skill = register_skill(skill_entry_of<Hop, HopConfig>("hop", "Hop", "h", load_hop_config));
  return skill;
}

// A root with the shipped configs and configs/skills/hop.json.
void write_root_with_hop(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  const fs::path shipped = project_root() / "configs";
  fs::create_directories(root / "configs/skills");
  for (const auto& e : fs::directory_iterator(shipped))
    if (e.path().filename() != "skills") fs::create_directory_symlink(e.path(), root / "configs" / e.path().filename());
  for (const auto& e : fs::directory_iterator(shipped / "skills"))
    fs::create_symlink(e.path(), root / "configs/skills" / e.path().filename());
  std::ofstream(root / "configs/skills/hop.json") << R"({"height_range": [0.3, 0.4], "hold": 0.2})";
}

}  // namespace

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

TEST(SkillTable, RegisteringRefusesATakenNameOrKeyAndAnEntryWithoutItsParts) {
  hop();
  auto refused = [](SkillEntry e) {
    try {
      register_skill(std::move(e));
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  auto entry = [](std::string name, std::string key) {
    return skill_entry_of<Hop, HopConfig>(std::move(name), "Other", std::move(key), load_hop_config);
  };
  EXPECT_EQ(refused(entry("backflip", "x")), "register_skill 'backflip': name: taken");
  EXPECT_EQ(refused(entry("hop", "x")), "register_skill 'hop': name: taken");
  EXPECT_EQ(refused(entry("skip", "j")), "register_skill 'skip': key: 'j' is jump's");
  EXPECT_EQ(refused(entry("skip", "J")), "register_skill 'skip': key: must be one lower-case letter");
  EXPECT_EQ(refused(entry("none", "x")), "register_skill 'none': name: must be a name other than '' and 'none'");
  SkillEntry no_state = entry("skip", "x");
  no_state.make_state = nullptr;
  EXPECT_EQ(refused(no_state), "register_skill 'skip': make_state: missing");
  EXPECT_EQ(skill_from_name("skip"), std::nullopt);
}

TEST(SkillTable, ARegisteredSkillIsLoadedFromItsFileAndOfferedByThePolicy) {
  const Skill skill = hop();
  EXPECT_EQ(skill_from_name("hop"), skill);
  EXPECT_EQ(skill_names().back(), "hop");
  EXPECT_FALSE(is_flip(skill));

  const Policy without(load_policy_config(project_root()));  // no configs/skills/hop.json there
  EXPECT_FALSE(without.skill_available(skill));

  test::TempDir dir;
  write_root_with_hop(dir.path);
  const PolicyConfig config = load_policy_config(dir.path);
  const Policy policy(config);
  ASSERT_TRUE(policy.skill_available(skill));
  EXPECT_EQ(policy.height_range(skill), (std::array<double, 2>{0.3, 0.4}));
  EXPECT_TRUE(policy.skill_available(Skill::Backflip)) << "the built-ins load as before";
}

TEST(SkillTable, ARegisteredSkillRunsInTheSkillSlotAndHandsBackToLocomotion) {
  const Skill skill = hop();
  TrialSetup setup = load_trial_setup(project_root());
  setup.policy.skill_configs["hop"] = HopConfig{};
  Episode episode(setup.engine, setup.policy);
  episode.add_builtin_estimator("truth");
  episode.reset(3);
  Command c;
  c.vx = 0.3;
  c.jump_height = 0.32;
  episode.set_command(c);
  while (episode.sim().time() < 1.0) episode.tick();
  EXPECT_EQ(episode.request_skill(Skill::None).rfind("skill 'none' is not available", 0), 0u);
  ASSERT_EQ(episode.request_skill(skill), "");
  bool ran = false;
  while (episode.sim().time() < 3.0 && !(ran && episode.policy().state() == StateId::Locomotion)) {
    episode.tick();
    ran |= episode.policy().state() == StateId::Skill && std::string(episode.policy().skill_phase()) == "hold";
  }
  EXPECT_TRUE(ran) << "the hop held the skill slot";
  EXPECT_EQ(episode.policy().state(), StateId::Locomotion);
  EXPECT_EQ(episode.policy().skill_report().text.rfind("hop landed", 0), 0u) << episode.policy().skill_report().text;
}

}  // namespace set
