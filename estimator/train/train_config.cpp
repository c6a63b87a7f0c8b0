#include "estimator/train/train_config.h"

#include <fstream>

#include "common/config_reader.h"
#include "common/json_text.h"

namespace set {

nlohmann::json TrainConfig::to_json() const {
  nlohmann::json arch = model == "set" ? set.to_json() : mlp.to_json();
  nlohmann::json j = {{"model", model},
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
  if (unroll.steps > 0) j["unroll"] = {{"steps", unroll.steps}, {"gradient", unroll.gradient}};  // absent when off
  if (stop.patience > 0) j["stop"] = {{"patience", stop.patience}, {"min_delta", stop.min_delta}};
  if (huber_delta > 0) j["huber_delta"] = huber_delta;  // absent for the squared error
  return j;
}

TrainConfig parse_train_config(const nlohmann::json& json, const std::string& file) {
  ConfigReader r(json, file);
  TrainConfig c;
  r.read("model", c.model, {"set", "mlp"});
  ConfigReader arch = r.child("architecture");
  if (c.model == "set") c.set = SetConfig::from_reader(arch);
  else c.mlp = MlpConfig::from_reader(arch);
  arch.finish();
  r.read("steps", c.steps, 1, 10'000'000);
  r.read("batch_size", c.batch_size, 1, 65536);
  r.read("chunk_size", c.chunk_size, 1, 65536);
  if (c.batch_size % c.chunk_size != 0) r.fail("chunk_size", "must divide batch_size (" + std::to_string(c.batch_size) + ")");
  r.read("threads", c.threads, 1, 256);
  r.read("learning_rate", c.learning_rate, 1e-7, 1.0);
  r.read("min_learning_rate", c.min_learning_rate, 0.0, c.learning_rate);
  r.read("warmup_steps", c.warmup_steps, 0, c.steps);
  r.read("weight_decay", c.adamw.weight_decay, 0.0, 10.0);
  r.read("beta1", c.adamw.beta1, 0.0, 0.999999);
  r.read("beta2", c.adamw.beta2, 0.0, 0.999999);
  r.read("grad_clip", c.grad_clip, 0.0, 1e6);
  r.read("feedback_noise_std", c.feedback_noise_std, 0.0, 10.0);
  if (r.has("drop_command_inputs")) c.drop_command_inputs = r.boolean("drop_command_inputs");
  if (r.has("huber_delta")) r.read("huber_delta", c.huber_delta, 0.0, 100.0);
  if (r.has("unroll")) {
    if (c.model != "set") r.fail("unroll", "is for SET only (model '" + c.model + "' feeds nothing back)");
    if (!c.set.feedback) r.fail("unroll", "needs fed-back o' tokens (architecture.feedback is false)");
    r.read_section("unroll", c.unroll, [](ConfigReader& u, UnrollConfig& out) {
      u.read("steps", out.steps, 1, 1024);
      u.read("gradient", out.gradient);
    });
  }
  if (r.has("stop"))
    r.read_section("stop", c.stop, [](ConfigReader& s, StopConfig& out) {
      s.read("patience", out.patience, 1, 1'000'000);
      s.read("min_delta", out.min_delta, 0.0, 1e6);
    });
  r.read("eval_every", c.eval_every, 1, 10'000'000);
  r.read("val_windows", c.val_windows, 1, 10'000'000);
  r.read("val_fraction", c.val_fraction, 0.0, 0.5);
  r.read("test_fraction", c.test_fraction, 0.0, 0.5);
  r.read("split_seed", c.split_seed, 0, 2'000'000'000);
  r.read("seed", c.seed, 0, 2'000'000'000);
  r.finish();
  return c;
}

TrainConfig read_train_config(const std::filesystem::path& file) {
  ConfigReader probe = ConfigReader::from_file(file);  // opens and parses, with file-named errors
  std::ifstream in(file);
  return parse_train_config(parse_json(in), file.string());
}

}  // namespace set
