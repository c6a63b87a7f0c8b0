#pragma once
// `set-inspector record`: a scenario played headless and deterministically, rendered at the
// video's frame times in sim time, written as H.264 / yuv420p / +faststart MP4.
//
// Frame k (k = 0 .. fps × duration − 1) shows the state at the first policy tick at or after
// k / fps of scenario time, so the video lasts exactly the scenario's duration whatever the
// machine's speed. With two estimators, two episodes (same scenario, same seed, each with its own
// estimator driving) are stepped to each frame time in turn and rendered side by side.
//
// A sim thread steps the episodes and hands frame states to the calling thread, which does all the
// GL work (render, read back); a writer thread draws each panel's overlay on the CPU, puts the
// panels side by side and feeds ffmpeg (its own process, so it encodes on the other core).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/policy/policy_config.h"

namespace set::video {

// A bad request (argument, scenario, estimator): nothing was written.
struct RecordError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RecordOptions {
  std::filesystem::path root;      // project root (configs/, assets/)
  std::filesystem::path scenario;  // scenario file
  std::filesystem::path out;       // the MP4 to write
  std::vector<std::string> estimators;  // 1 or 2 drivers; empty: the scenario's "estimator", else truth
  std::shared_ptr<const LearnedWalk> learned_walk;  // the policy: a learned walking one, or null for the model's
  std::optional<uint64_t> seed;         // overrides the scenario's seed
  int fps = 30;
  int width = 1280, height = 720;  // even
  std::string camera = "track";    // engine/render camera_names()
  bool overlay = true;             // plots and text burned in
  bool shadows = false;            // about 2x the software-rendering cost, as in serve
  int crf = 18;
  std::string preset = "veryfast";
  std::string ffmpeg = "ffmpeg";
  // Called after each frame is written (frame count so far, total).
  std::function<void(long done, long total)> progress;
  // Tests: sees each frame as it goes to the encoder (index, width × height × 3 RGB, bottom row first).
  std::function<void(long index, const std::vector<unsigned char>& rgb)> frame_tap;
  const std::atomic<bool>* cancel = nullptr;  // set (e.g. by SIGINT): stop, remove the file, throw
};

struct RecordResult {
  long frames = 0;
  double duration = 0;       // s of scenario (= frames / fps)
  double wall_seconds = 0;   // the whole run, GL and ffmpeg start included
  double speed = 0;          // duration / wall_seconds: × real time
  std::vector<std::string> drivers;  // what each panel's estimator resolved to ("set:walk")
  std::vector<std::string> notes;    // estimator fallbacks, refused skill requests
  // Mean milliseconds per frame in each stage (the sim thread runs beside the others). compose_ms:
  // the CPU overlay (on the writer thread); encode_wait_ms: side by side and the pipe to ffmpeg.
  double sim_ms = 0, render_ms = 0, compose_ms = 0, encode_wait_ms = 0;
  int width = 0, height = 0, fps = 0;
};

// Checks everything that can be checked before any work (size, fps, camera, output folder,
// estimator count): throws RecordError naming the flag.
void check_record_options(const RecordOptions& options);

// Runs the whole recording. Throws RecordError (bad arguments, scenario or estimator: no file
// is created), VideoError (ffmpeg missing or failing: the file is removed) or std::runtime_error.
RecordResult record_scenario(const RecordOptions& options);

// "set,mlp" -> {"set", "mlp"}; throws RecordError for an empty name or more than two.
std::vector<std::string> split_estimators(const std::string& list);
// "1280x720" -> {1280, 720}; throws RecordError.
std::pair<int, int> parse_size(const std::string& text);

}  // namespace set::video
