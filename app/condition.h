#pragma once
// --condition NAME, shared by eval --scenario and tune: nominal (the configs as they are) or
// stress (the paper suite's stronger noise and randomization, configs/evaluation/paper.json "stress").
#include <filesystem>
#include <string>

#include "app/cli.h"
#include "engine/robot/config.h"

namespace set::app {

cli::Flag condition_flag(const std::string& applies_to);
// Applies the condition --condition names to engine; returns its name. Throws cli::UsageError on
// an unknown name or a bad paper.json.
std::string apply_condition(const cli::Args& args, const std::filesystem::path& root, EngineConfig& engine);

}  // namespace set::app
