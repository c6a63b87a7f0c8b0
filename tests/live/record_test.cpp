// `record` end to end: a short scenario rendered headless to MP4, read back with ffprobe and
// ffmpeg, and compared with the same frames rendered directly.
#include "engine/live/video/recorder.h"

#include <algorithm>
#include <functional>
#include <map>

#include "common/paths.h"
#include "engine/robot/estimator_factory.h"
#include "engine/live/render/renderer.h"
#include "engine/live/video/mp4_writer.h"
#include "engine/scenario/player.h"
#include "tests/live/video_support.h"

namespace set::video {
namespace {

using namespace set::video::test;

RecordOptions small_options(const TempDir& dir, const fs::path& scenario) {
  RecordOptions o;
  o.root = project_root();
  o.scenario = scenario;
  o.out = dir.path / "out.mp4";
  o.width = 320, o.height = 240, o.fps = 30;
  return o;
}

void expect_playable_mp4(const fs::path& file, int width, int height, int fps, double duration) {
  nlohmann::json p = probe(file);
  expect_h264_yuv420p(p, width, height);
  const auto& s = p["streams"][0];
  EXPECT_EQ(s["r_frame_rate"], std::to_string(fps) + "/1");
  const long frames = std::stol(s["nb_read_frames"].get<std::string>());
  EXPECT_NEAR(frames, fps * duration, 1.0);
  const double d = std::stod(p["format"]["duration"].get<std::string>());
  EXPECT_NEAR(d, duration, 1.0 / fps + 1e-6) << "the video lasts the scenario's duration";
  expect_index_before_data(file);
}

TEST(Record, ShortScenarioGivesAnH264Yuv420pFaststartMp4OfExactlyItsDuration) {
  TempDir dir;
  RecordOptions o = small_options(dir, dir.write("s.json", short_scenario(2.0)));
  long progress_calls = 0, last = 0;
  o.progress = [&](long done, long total) {
    ++progress_calls;
    last = done;
    EXPECT_EQ(total, 60);
  };
  RecordResult r = record_scenario(o);
  EXPECT_EQ(r.frames, 60);
  EXPECT_DOUBLE_EQ(r.duration, 2.0);
  EXPECT_EQ(progress_calls, 60);
  EXPECT_EQ(last, 60);
  ASSERT_EQ(r.drivers.size(), 1u);
  EXPECT_EQ(r.drivers[0], "truth");  // the scenario names none
  expect_playable_mp4(o.out, 320, 240, 30, 2.0);
  EXPECT_EQ(dir.entries().size(), 2u) << "the scenario and the video, no temporary file";
}

// A frame decoded from the MP4 against the same frame rendered directly: an Episode played to
// frame k's time by the same scenario player, rendered by the renderer from the fixed camera.
TEST(Record, ADecodedFrameMatchesTheSameFrameRenderedDirectly) {
  TempDir dir;
  const fs::path scenario = dir.write("s.json", short_scenario(2.0, 5));
  RecordOptions o = small_options(dir, scenario);
  o.camera = "fixed";
  o.overlay = false;
  record_scenario(o);

  Scenario script = read_scenario(scenario, CommandRange{});
  EngineConfig engine = load_engine_config(project_root());
  engine.randomization.enabled = *script.randomization;
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"truth"}, project_root());
  ScenarioPlayer player(episode, script, {"truth"});
  player.reset();
  render::RenderOptions ro;
  ro.width = 320, ro.height = 240, ro.shadows = false;
  render::Renderer renderer(episode.sim().model(), episode.sim().index().trunk_body, ro);
  std::map<long, double> score;
  for (long k : {0L, 31L, 59L}) {
    player.advance_to(static_cast<double>(k) / 30);
    renderer.render(episode.sim().data()->qpos, "fixed");
    auto direct = flipped(renderer.rgb(), 320, 240);
    auto decoded = decode_frame(o.out, k, 320, 240);
    score[k] = psnr(direct, decoded);
    std::printf("frame %ld: PSNR %.1f dB against the direct render\n", k, score[k]);
    EXPECT_GE(score[k], 30.0) << "frame " << k;
  }
  // The robot moves: frame 59 rendered directly does not match frame 0 of the video as well.
  renderer.render(episode.sim().data()->qpos, "fixed");
  const double other = psnr(flipped(renderer.rgb(), 320, 240), decode_frame(o.out, 0, 320, 240));
  std::printf("frame 59 rendered vs frame 0 decoded: PSNR %.1f dB\n", other);
  EXPECT_LT(other, score[59]);
}

// With the overlay on, the picture under it is the same render (first frame included: the
// overlay's GL setup must not cost the renderer its framebuffer).
TEST(Record, TheOverlayLeavesThePictureOutsideItUntouched) {
  TempDir dir;
  const fs::path scenario = dir.write("s.json", short_scenario(1.0, 5));
  std::map<long, std::vector<unsigned char>> with, without;
  for (bool overlay : {true, false}) {
    RecordOptions o = small_options(dir, scenario);
    o.width = 640, o.height = 480;  // the full overlay: text block top left, plots along the bottom
    o.camera = "fixed";
    o.overlay = overlay;
    o.out = dir.path / (overlay ? "with.mp4" : "without.mp4");
    auto& frames = overlay ? with : without;
    o.frame_tap = [&](long k, const std::vector<unsigned char>& rgb) {
      if (k == 0 || k == 20) frames[k] = rgb;
    };
    record_scenario(o);
  }
  for (long k : {0L, 20L}) {
    ASSERT_EQ(with[k].size(), without[k].size());
    double inside = 0, outside = 0;  // mean |difference|: rows 160..300 right of the text block; bottom plots
    for (int y = 160; y < 300; ++y)
      for (int x = 400 * 3; x < 620 * 3; ++x) outside += std::abs(int(with[k][y * 640 * 3 + x]) - int(without[k][y * 640 * 3 + x]));
    for (int y = 10; y < 130; ++y)
      for (int x = 20 * 3; x < 300 * 3; ++x) inside += std::abs(int(with[k][y * 640 * 3 + x]) - int(without[k][y * 640 * 3 + x]));
    EXPECT_LT(outside / (140.0 * 220 * 3), 0.05) << "frame " << k;
    EXPECT_GT(inside / (120.0 * 280 * 3), 5.0) << "frame " << k << ": the plots are there";
  }
}

// With the overlay and two panels (two episodes, each estimator driving), the frames that went
// into the encoder come back out of the MP4 (PSNR >= 30 dB, the overlay's text and plots included).
TEST(Record, SideBySideWithOverlayDecodesToTheFramesThatWereEncoded) {
  TempDir dir;
  RecordOptions o = small_options(dir, dir.write("s.json", short_scenario(2.0)));
  o.estimators = {"truth", "kf"};
  o.width = 640, o.height = 360;  // panels of 320 x 360: big enough for the plots
  std::map<long, std::vector<unsigned char>> tapped;
  o.frame_tap = [&](long k, const std::vector<unsigned char>& rgb) {
    if (k == 15 || k == 45) tapped[k] = rgb;
  };
  RecordResult r = record_scenario(o);
  ASSERT_EQ(r.drivers.size(), 2u);
  EXPECT_EQ(r.drivers[0], "truth");
  EXPECT_EQ(r.drivers[1], "kf");
  expect_playable_mp4(o.out, 640, 360, 30, 2.0);
  ASSERT_EQ(tapped.size(), 2u);
  for (auto& [k, rgb] : tapped) {
    ASSERT_EQ(rgb.size(), 640u * 360u * 3u);
    const double db = psnr(flipped(rgb, 640, 360), decode_frame(o.out, k, 640, 360));
    std::printf("frame %ld: PSNR %.1f dB against the encoded frame (overlay, two panels)\n", k, db);
    EXPECT_GE(db, 30.0) << "frame " << k;
  }
  // The two panels differ (two robots, each driven by its own estimator, each labelled).
  const auto& f = tapped[45];
  double diff = 0;
  for (int y = 0; y < 360; ++y)
    for (int x = 0; x < 320 * 3; ++x) diff += std::abs(int(f[y * 640 * 3 + x]) - int(f[y * 640 * 3 + 320 * 3 + x]));
  EXPECT_GT(diff / (360.0 * 320 * 3), 0.5);
}

TEST(Record, IsDeterministicForOneSeed) {
  TempDir dir;
  const fs::path scenario = dir.write("s.json", short_scenario(1.0));
  std::vector<std::vector<unsigned char>> runs;
  for (int i = 0; i < 2; ++i) {
    RecordOptions o = small_options(dir, scenario);
    o.width = 160, o.height = 120;
    o.out = dir.path / ("run" + std::to_string(i) + ".mp4");
    o.frame_tap = [&](long k, const std::vector<unsigned char>& rgb) {
      if (k == 29) runs.push_back(rgb);
    };
    record_scenario(o);
  }
  ASSERT_EQ(runs.size(), 2u);
  // Same scenario, same seed: the same last frame (llvmpipe may round a handful of pixels apart).
  EXPECT_GE(psnr(runs[0], runs[1]), 60.0);
}

// ---- bad requests: a clear error, and no file left behind ------------------------------------

// A project root under `at` that is the real one less configs/skills/NAME.json for each of `skills`
// (the rest linked, not copied): a policy without those skills, whichever configs ship.
fs::path root_without_skills(const TempDir& at, const std::vector<std::string>& skills) {
  const fs::path real = project_root(), root = at.path / "root";
  fs::create_directories(root / "configs" / "skills");
  for (const auto& e : fs::directory_iterator(real))
    if (e.path().filename() != "configs") fs::create_directory_symlink(e.path(), root / e.path().filename());
  for (const auto& e : fs::directory_iterator(real / "configs"))
    if (e.path().filename() != "skills") fs::create_symlink(e.path(), root / "configs" / e.path().filename());
  for (const auto& e : fs::directory_iterator(real / "configs" / "skills")) {
    const std::string name = e.path().stem().string();
    if (std::find(skills.begin(), skills.end(), name) == skills.end())
      fs::create_symlink(e.path(), root / "configs" / "skills" / e.path().filename());
  }
  return root;
}

const char* kBackflipScenario = R"({"seed": 1, "duration": 1, "initial": {"pose": "stand", "state": "locomotion"},
                                    "events": [{"t": 0.5, "type": "jump", "skill": "backflip"}]})";

void expect_refused(const RecordOptions& o, const std::string& says, const TempDir& dir, size_t files_before) {
  try {
    record_scenario(o);
    ADD_FAILURE() << "recorded although it should refuse (" << says << ")";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::is_regular_file(o.out));
  EXPECT_EQ(dir.entries().size(), files_before) << "something was left behind";
}

TEST(Record, RefusesBadRequestsWithAClearErrorAndLeavesNothing) {
  TempDir dir;
  const fs::path good = dir.write("good.json", short_scenario(1.0));
  auto base = [&] {
    RecordOptions o = small_options(dir, good);
    o.out = dir.path / "x.mp4";
    return o;
  };
  size_t n = dir.entries().size();
  RecordOptions o = base();
  o.width = 321;
  expect_refused(o, "even", dir, n);
  o = base();
  o.out = dir.path / "missing-folder" / "x.mp4";
  expect_refused(o, "does not exist", dir, n);
  o = base();
  o.out = dir.path;
  expect_refused(o, "folder", dir, n);
  o = base();
  o.camera = "drone";
  expect_refused(o, "--camera: unknown camera 'drone'", dir, n);
  o = base();
  o.estimators = {"oracle"};
  expect_refused(o, "--estimator", dir, n);
  o = base();
  o.estimators = {"set:nosuchtask"};
  expect_refused(o, "--estimator", dir, n);
  o = base();
  o.scenario = dir.path / "nope.json";
  expect_refused(o, "cannot read scenario", dir, n);
  o = base();
  o.scenario = dir.write("broken.json", "{\"seed\": 1, ");
  ++n;
  expect_refused(o, "not valid JSON", dir, n);
  o = base();
  o.scenario = dir.write("noduration.json", R"({"seed": 1, "events": []})");
  ++n;
  expect_refused(o, "duration: missing", dir, n);
  o = base();
  o.scenario = dir.write("badevent.json", R"({"seed": 1, "duration": 1, "events": [{"t": 0.5, "type": "teleport"}]})");
  ++n;
  expect_refused(o, "events[0].type", dir, n);
  o = base();
  TempDir flipless;  // apart from dir, whose entries are counted
  o.root = root_without_skills(flipless, {"backflip", "sideflip"});
  o.scenario = dir.write("flip.json", kBackflipScenario);
  ++n;
  expect_refused(o, "'backflip' is not available", dir, n);
  o = base();
  o.scenario = dir.write("badvx.json", R"({"seed": 1, "duration": 1, "events": [{"t": 0.5, "type": "command", "vx": 9}]})");
  ++n;
  expect_refused(o, "events[0].vx", dir, n);
  o = base();
  o.ffmpeg = "set-no-such-ffmpeg";
  expect_refused(o, "not installed", dir, n);
}

TEST(Record, AScenarioWithTheShippedBackflipIsRecordedAndTheFlipRequested) {
  TempDir dir;
  RecordOptions o = small_options(dir, dir.write("flip.json", kBackflipScenario));
  RecordResult r = record_scenario(o);
  EXPECT_EQ(r.frames, 30);
  EXPECT_TRUE(fs::is_regular_file(o.out));
  for (const auto& note : r.notes) EXPECT_EQ(note.find("backflip"), std::string::npos) << "refused: " << note;
}

TEST(Record, CancellingMidwayRemovesThePartialFile) {
  TempDir dir;
  RecordOptions o = small_options(dir, dir.write("s.json", short_scenario(2.0)));
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  o.progress = [&](long done, long) {
    if (done == 10) cancel = true;
  };
  EXPECT_THROW(record_scenario(o), RecordError);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"s.json"});
}

TEST(Record, FindsShippedScenariosByNameOrFromTheRoot) {
  const fs::path root = project_root();
  EXPECT_EQ(resolve_scenario("showcase", root), root / "configs/scenarios/showcase.json");
  EXPECT_EQ(resolve_scenario("walk.json", root), root / "configs/scenarios/walk.json");
  EXPECT_EQ(resolve_scenario("configs/scenarios/jump.json", root).lexically_normal(),
            fs::exists("configs/scenarios/jump.json") ? fs::path("configs/scenarios/jump.json")
                                                      : (root / "configs/scenarios/jump.json").lexically_normal());
  EXPECT_EQ(resolve_scenario("no-such-scenario", root), fs::path("no-such-scenario"));
}

TEST(Record, ParsesSizesAndEstimatorLists) {
  EXPECT_EQ(parse_size("1280x720"), std::make_pair(1280, 720));
  EXPECT_THROW(parse_size("1280"), RecordError);
  EXPECT_THROW(parse_size("x720"), RecordError);
  EXPECT_THROW(parse_size("12a0x720"), RecordError);
  EXPECT_EQ(split_estimators("set,mlp"), (std::vector<std::string>{"set", "mlp"}));
  EXPECT_EQ(split_estimators("kf"), (std::vector<std::string>{"kf"}));
  EXPECT_THROW(split_estimators("set,"), RecordError);
  EXPECT_THROW(split_estimators("a,b,c"), RecordError);
}

}  // namespace
}  // namespace set::video
