// The estimator registry: the built-in kinds in their order and what each offers; a kind
// registered from outside is found, listed after them and made; bad registrations are refused.
#include "estimator/registry/registry.h"

#include <gtest/gtest.h>

namespace set {
namespace {

class ConstantEstimator : public Estimator {
 public:
  void reset() override {}
  Privileged update(const Observation&, const ImuExtension&) override { return {0.25, 0, 0, 0}; }
  std::string_view name() const override { return "constant"; }
};

EstimatorKind constant_kind(const std::string& name) {
  EstimatorKind kind;
  kind.name = name;
  kind.summary = "a constant";
  kind.made = EstimatorKind::Made::FromConfig;
  kind.make = [](const EstimatorSource&) { return std::make_unique<ConstantEstimator>(); };
  return kind;
}

TEST(EstimatorRegistry, BuiltInKindsComeFirstInTheirOrder) {
  const std::vector<std::string> builtin = {"set", "set-tf", "mlp", "kf", "truth", "none"};
  const std::vector<std::string> names = estimator_kind_names();
  ASSERT_GE(names.size(), builtin.size());
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 6), builtin);
  for (const auto& name : builtin) EXPECT_FALSE(find_estimator_kind(name)->registered) << name;
}

TEST(EstimatorRegistry, EachBuiltInKindSaysHowItIsMadeAndWhatItOffers) {
  using Made = EstimatorKind::Made;
  const EstimatorKind& set = *find_estimator_kind("set");
  EXPECT_EQ(set.made, Made::FromWeights);
  EXPECT_TRUE(set.trains());
  EXPECT_EQ(set.trains_as, "set");
  EXPECT_TRUE(set.feeds_back);
  EXPECT_TRUE(set.attends);
  EXPECT_EQ(find_estimator_kind("set-tf")->trains_as, "set");
  const EstimatorKind& mlp = *find_estimator_kind("mlp");
  EXPECT_EQ(mlp.trains_as, "mlp");
  EXPECT_FALSE(mlp.feeds_back);
  const EstimatorKind& kf = *find_estimator_kind("kf");
  EXPECT_EQ(kf.made, Made::FromConfig);
  EXPECT_FALSE(kf.trains());
  EXPECT_NE(kf.make, nullptr);
  for (const char* name : {"truth", "none"}) {
    EXPECT_EQ(find_estimator_kind(name)->made, Made::ByEpisode);
    EXPECT_EQ(find_estimator_kind(name)->make, nullptr);
  }
  EXPECT_EQ(find_estimator_kind("nope"), nullptr);
  EXPECT_EQ(estimator_kind_names([](const EstimatorKind& k) { return k.trains(); }),
            (std::vector<std::string>{"set", "set-tf", "mlp"}));
}

TEST(EstimatorRegistry, ARegisteredKindIsFoundListedLastAndMade) {
  register_estimator_kind(constant_kind("registry-test-constant"));
  const EstimatorKind* kind = find_estimator_kind("registry-test-constant");
  ASSERT_NE(kind, nullptr);
  EXPECT_TRUE(kind->registered);
  EXPECT_EQ(estimator_kind_names().back(), "registry-test-constant");
  const auto estimator = kind->make({});
  EXPECT_DOUBLE_EQ(estimator->update({}, {}).h, 0.25);
  EXPECT_EQ(estimator->teacher_forcing(), nullptr);
  EXPECT_EQ(estimator->attention(), nullptr);
}

TEST(EstimatorRegistry, BadRegistrationsAreRefusedWithTheirReason) {
  auto refused = [](EstimatorKind kind, const std::string& why) {
    try {
      register_estimator_kind(std::move(kind));
      ADD_FAILURE() << "accepted, expected: " << why;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused(constant_kind(""), "non-empty");
  refused(constant_kind("a:b"), "without ':'");
  refused(constant_kind("kf"), "already registered");
  EstimatorKind no_make = constant_kind("registry-test-no-make");
  no_make.make = nullptr;
  refused(no_make, "no make function");
  EstimatorKind by_episode = constant_kind("registry-test-episode");
  by_episode.made = EstimatorKind::Made::ByEpisode;
  refused(by_episode, "only truth and none");
  EstimatorKind half_trained = constant_kind("registry-test-train");
  half_trained.trains_as = "set";
  refused(half_trained, "names its training model");
  EXPECT_EQ(find_estimator_kind("registry-test-no-make"), nullptr);
}

}  // namespace
}  // namespace set
