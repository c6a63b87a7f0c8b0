#include "estimator/train/train_config.h"

#include <fstream>

#include "common/config_reader.h"

namespace set {

nlohmann::json TrainConfig::to_json() const {
  nlohmann::json arch = model == "set" ? set.to_json() : mlp.to_json();
  return {{"model", model},
          {"architecture", arch},
          {"steps", steps},
          {"batch_size", batch_size},
          {"chunk_size", chunk_size},
          {"threads", threads},
          {"learning_rate", learning_rate},
          {"min_learning_rate", min_learning_rate},
          {"warmup_steps", warmup_steps},
          {"weight_decay", adamw.weight_decay},
          {"beta1", adamw.beta1},
          {"beta2", adamw.beta2},
          {"grad_clip", grad_clip},
          {"feedback_noise_std", feedback_noise_std},
          {"drop_command_inputs", drop_command_inputs},
          {"eval_every", eval_every},
          {"val_windows", val_windows},
          {"val_fraction", val_fraction},
          {"test_fraction", test_fraction},
          {"split_seed", split_seed},
          {"seed", seed}};
}

TrainConfig parse_train_config(const nlohmann::json& json, const std::string& file) {
  ConfigReader r(json, file);
  TrainConfig c;
  c.model = r.string("model", {"set", "mlp"});
  ConfigReader arch = r.child("architecture");
  if (c.model == "set") c.set = SetConfig::from_reader(arch);
  else c.mlp = MlpConfig::from_reader(arch);
  arch.finish();
  c.steps = r.integer("steps", 1, 10'000'000);
  c.batch_size = r.integer("batch_size", 1, 65536);
  c.chunk_size = r.integer("chunk_size", 1, 65536);
  if (c.batch_size % c.chunk_size != 0) r.fail("chunk_size", "must divide batch_size (" + std::to_string(c.batch_size) + ")");
  c.threads = r.integer("threads", 1, 256);
  c.learning_rate = r.number("learning_rate", 1e-7, 1.0);
  c.min_learning_rate = r.number("min_learning_rate", 0.0, c.learning_rate);
  c.warmup_steps = r.integer("warmup_steps", 0, c.steps);
  c.adamw.weight_decay = r.number("weight_decay", 0.0, 10.0);
  c.adamw.beta1 = r.number("beta1", 0.0, 0.999999);
  c.adamw.beta2 = r.number("beta2", 0.0, 0.999999);
  c.grad_clip = r.number("grad_clip", 0.0, 1e6);
  c.feedback_noise_std = r.number("feedback_noise_std", 0.0, 10.0);
  if (r.has("drop_command_inputs")) c.drop_command_inputs = r.boolean("drop_command_inputs");
  c.eval_every = r.integer("eval_every", 1, 10'000'000);
  c.val_windows = r.integer("val_windows", 1, 10'000'000);
  c.val_fraction = r.number("val_fraction", 0.0, 0.5);
  c.test_fraction = r.number("test_fraction", 0.0, 0.5);
  c.split_seed = static_cast<uint64_t>(r.integer("split_seed", 0, 2'000'000'000));
  c.seed = static_cast<uint64_t>(r.integer("seed", 0, 2'000'000'000));
  r.finish();
  return c;
}

TrainConfig read_train_config(const std::filesystem::path& file) {
  ConfigReader probe = ConfigReader::from_file(file);  // opens and parses, with file-named errors
  std::ifstream in(file);
  return parse_train_config(nlohmann::json::parse(in), file.string());
}

}  // namespace set
