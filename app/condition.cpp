#include "app/condition.h"

#include "common/config_reader.h"
#include "engine/lab/evaluation/paper_suite.h"

namespace set::app {

cli::Flag condition_flag(const std::string& applies_to) {
  return {"condition", "NAME",
          applies_to +
              "nominal (the configs as they are) or stress (the paper suite's stronger noise and randomization, "
              "configs/evaluation/paper.json \"stress\")",
          "nominal"};
}

std::string apply_condition(const cli::Args& args, const std::filesystem::path& root, EngineConfig& engine) {
  const std::string condition = args.has("condition") ? args.str("condition") : "nominal";
  if (condition == "stress") {
    try {
      engine = stressed(engine, paper_config(root));
    } catch (const ConfigError& e) {
      throw cli::UsageError(std::string("--condition stress: ") + e.what());
    }
  } else if (condition != "nominal") {
    throw cli::UsageError("--condition: '" + condition + "' is neither nominal nor stress");
  }
  return condition;
}

}  // namespace set::app
