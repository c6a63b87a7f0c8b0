// The REST API, one row per route. Handlers check the body (web/json_body.h), call the session
// and answer JSON; the wrapper in server.cpp turns thrown errors into 4xx JSON answers.
#include <chrono>

#include "common/json_text.h"
#include "common/text.h"
#include "engine/live/render/renderer.h"
#include "engine/policy/policy.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/registry/registry.h"
#include "web/json_body.h"
#include "web/server_context.h"
#include "web/telemetry_format.h"

namespace set::web {

namespace {

using namespace std::chrono_literals;

// Every POST answers once its request applied at a tick boundary (or says it is still queued).
void accepted(ServerContext& ctx, httplib::Response& res, uint64_t id,
              nlohmann::json extra = nlohmann::json::object()) {
  bool applied = ctx.session.wait_applied(id, 250ms);
  res.set_header("X-Request-Applied", applied ? "1" : "0");  // counted by the route wrapper
  extra["ok"] = true;
  extra["id"] = id;
  extra["applied"] = applied;
  extra["time"] = ctx.session.status().scenario_time;
  json_reply(res, extra);
}

nlohmann::json video_json(ServerContext& ctx) {
  render::RenderLoop* v = ctx.video;
  auto frame = v ? v->frames().latest() : nullptr;
  nlohmann::json j = {{"available", v && (!v->ready() || v->failure().empty())},
                      {"viewers", ctx.video_clients.load()},
                      {"max_viewers", ctx.options.max_stream_clients}};
  if (v) {
    auto st = v->stats();
    j["camera"] = v->camera();
    j["fps"] = st.fps;
    j["render_ms"] = std::round(st.render_ms * 100) / 100;
    j["jpeg_ms"] = std::round(st.jpeg_ms * 100) / 100;
    j["width"] = v->options().width;
    j["height"] = v->options().height;
    if (!v->failure().empty()) j["failure"] = v->failure();
  }
  if (frame) {
    j["frame_seq"] = frame->seq;
    j["frame_time"] = frame->sim_time;
    j["frame_age_ms"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame->rendered_at).count();
  }
  return j;
}

nlohmann::json finished_json(const video::FinishedRecording& f) {
  return {{"number", f.number},
          {"frames", f.frames},
          {"duration", f.duration},
          {"bytes", f.bytes},
          {"repeated_frames", f.repeated},
          {"url", "/api/recording.mp4?n=" + std::to_string(f.number)}};
}

nlohmann::json recording_json(ServerContext& ctx) {
  if (!ctx.recorder) return {{"available", false}, {"recording", false}};
  video::RecorderStatus s = ctx.recorder->status();
  nlohmann::json j = {
      {"available", true}, {"recording", s.recording}, {"max_seconds", ctx.options.max_recording_seconds}};
  if (s.recording) {
    j["duration"] = std::round(s.duration * 100) / 100;
    j["full"] = s.full;
    j["fps"] = s.fps;
  }
  if (!s.error.empty()) j["error"] = s.error;
  if (s.last) j["last"] = finished_json(*s.last);
  return j;
}

// Every estimator kind of the registry, for the dashboard's lists: what it is and what it offers.
// The table is complete before the server starts: the state route builds this once.
nlohmann::json estimator_kinds_json() {
  static const char* made[] = {"episode", "config", "weights", "file"};
  nlohmann::json kinds = nlohmann::json::array();
  for (const auto& k : estimator_kind_table())
    kinds.push_back({{"name", k.name},
                     {"summary", k.summary},
                     {"made_from", made[static_cast<int>(k.made)]},
                     {"trains", k.trains()},
                     {"feeds_back", k.feeds_back},
                     {"attention", k.attends}});
  return kinds;
}

// Every skill of the skill table, in its order, for the dashboard's buttons: name, label, key,
// whether the driving policy has it and the apex targets it accepts there (null where it lacks it).
nlohmann::json skill_table_json(ServerContext& ctx) {
  nlohmann::json table = nlohmann::json::array();
  for (Skill s : all_skills()) {
    const SkillEntry& e = skill_entry(s);
    const auto range = ctx.session.skill_height_range(s);
    table.push_back(
        {{"name", e.name},
         {"label", e.label},
         {"key", e.key},
         {"available", ctx.session.skill_available(s)},
         {"height_range", range ? nlohmann::json(*range) : nlohmann::json(nullptr)},
         {"default_height", range ? nlohmann::json(Policy::default_height_in(*range)) : nlohmann::json(nullptr)}});
  }
  return table;
}

void get_state(ServerContext& ctx, const httplib::Request&, httplib::Response& res) {
  bool renderer_failed = ctx.video && ctx.video->ready() && !ctx.video->failure().empty();
  if (ctx.video && !ctx.video->frames().latest() && !renderer_failed) {
    res.set_header("Retry-After", "1");
    return json_error(res, 503, "starting: no video frame yet");
  }
  session::SessionStatus st = ctx.session.status();
  static const nlohmann::json estimator_kinds = estimator_kinds_json();
  const nlohmann::json skill_table = skill_table_json(ctx);
  nlohmann::json skills = nlohmann::json::object();  // name -> available, as the table has it
  for (const auto& e : skill_table) skills[e["name"].get<std::string>()] = e["available"];
  std::vector<std::string> notes;
  bool uplot = std::filesystem::is_regular_file(ctx.options.uplot_dir / "uPlot.iife.min.js");
  if (!uplot) notes.push_back("uPlot not installed (run npm ci): the dashboard draws simple canvas plots");
  for (const auto& m : ctx.session.missing_estimators()) notes.push_back("estimator " + m + " not loaded (no weights)");
  if (renderer_failed) notes.push_back("no video: " + ctx.video->failure());
  nlohmann::json state = {{"time", st.scenario_time},
                          {"paused", st.paused},
                          {"speed", st.speed},
                          {"real_time_factor", st.real_time_factor},
                          {"state", st.state},
                          {"policy", st.policy},
                          {"policies", ctx.session.policy_names()},
                          {"driver", st.driver},
                          {"seed", st.seed},
                          {"episode", st.episode},
                          {"command",
                           {{"vx", st.command.vx},
                            {"vy", st.command.vy},
                            {"yaw_rate", st.command.yaw_rate},
                            {"jump_height", st.command.jump_height}}},
                          {"reset_triggers", st.reset_triggers},
                          {"notice", {{"time", st.last_notice.time}, {"text", st.last_notice.text}}},
                          {"notices", st.notices},
                          {"divergences", st.divergences},
                          {"estimator_faults", st.faulted_estimators},
                          {"last_sample", st.last_sample},
                          {"applied_request", st.applied_request},
                          {"estimators", ctx.session.estimator_names()},
                          {"missing_estimators", ctx.session.missing_estimators()},
                          {"estimator_kinds", estimator_kinds},
                          {"skills", skills},
                          {"skill_table", skill_table},
                          {"cameras", render::camera_names()},
                          {"video", video_json(ctx)},
                          {"streams", {{"events", ctx.event_clients.load()}, {"max", ctx.options.max_stream_clients}}},
                          {"plots", uplot ? "uplot" : "canvas"},
                          {"recording", recording_json(ctx)},
                          {"save_last", save_last_json(ctx)},
                          {"requests",
                           {{"last_id", st.applied_request},
                            {"applied", ctx.posts_applied.load()},
                            {"late", ctx.posts_pending.load()},
                            {"refused", ctx.posts_refused.load()},
                            {"failed", ctx.posts_failed.load()}}},
                          {"notes", notes},
                          {"limits",
                           {{"speed", {Limits::kSpeedMin, Limits::kSpeedMax}},
                            {"push_dv", Limits::kPushDvMax},
                            {"push_force", Limits::kPushForceMax},
                            {"push_impulse", Limits::kPushImpulseMax},
                            {"push_duration", {Limits::kPushDurationMin, Limits::kPushDurationMax}},
                            {"jump_height", {Limits::kJumpHeightMin, Limits::kJumpHeightMax}}}}};
  state.update(review_state_json(ctx));
  json_reply(res, state);
}

void get_api(ServerContext&, const httplib::Request&, httplib::Response& res) {
  nlohmann::json list = nlohmann::json::array();
  list.push_back({{"method", "GET"}, {"path", "/events"}, {"summary", "SSE telemetry: data: {\"samples\": [...]}"}});
  list.push_back({{"method", "GET"}, {"path", "/video.mjpg"}, {"summary", "MJPEG video (X-Frame-Seq, X-Sim-Time)"}});
  for (const Route& r : routes())
    list.push_back({{"method", r.method}, {"path", r.shown ? r.shown : r.path}, {"summary", r.summary}});
  json_reply(res, {{"routes", list}});
}

void get_telemetry_csv(ServerContext& ctx, const httplib::Request&, httplib::Response& res) {
  res.set_header("Content-Disposition", "attachment; filename=\"telemetry.csv\"");
  res.set_content(telemetry_csv(ctx.session.samples_after(0), ctx.session.estimator_names()), "text/csv");
}

void get_scenario(ServerContext& ctx, const httplib::Request&, httplib::Response& res) {
  res.set_header("Content-Disposition", "attachment; filename=\"scenario.json\"");
  res.set_content(ctx.session.scenario().dump(2), "application/json");
}

void post_command(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"vx", "vy", "yaw_rate"});
  if (!body.has("vx") && !body.has("vy") && !body.has("yaw_rate"))
    throw HttpError(400, "vx", "give at least one of vx, vy, yaw_rate");
  Command now = ctx.session.status().command;  // fields left out keep their value
  auto field = [&](const char* name, double current) {
    if (!body.has(name)) return current;
    if (!body.json()[name].is_number()) throw HttpError(400, name, std::string(name) + ": must be a number");
    return body.json()[name].get<double>();
  };
  accepted(ctx, res,
           ctx.session.set_command(field("vx", now.vx), field("vy", now.vy), field("yaw_rate", now.yaw_rate)));
}

void post_jump(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"type", "height"});
  std::string type = body.string("type", skill_names());
  std::optional<double> height;
  if (body.has("height")) height = body.number("height", Limits::kJumpHeightMin, Limits::kJumpHeightMax, "m");
  Skill skill = *skill_from_name(type);
  if (!ctx.session.skill_available(skill)) {
    json_reply(res,
               {{"error", "skill not available yet: the policy has no " + type + " skill in this version"},
                {"status", 409},
                {"field", "type"},
                {"skill", type}},
               409);
    return;
  }
  accepted(ctx, res, ctx.session.request_skill(skill, height), {{"skill", type}});
}

void post_push(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"dv", "force", "direction", "duration", "frame"});
  nlohmann::json event = body.json();
  event["type"] = "push";
  accepted(ctx, res, ctx.session.push(std::get<PushRequest>(request_from_json(event, {}))));
}

void post_estimator(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"name"});
  std::string name = body.string("name");
  uint64_t id = ctx.session.set_estimator(name);  // "set" drives with "set:all" (index_of_estimator)
  const std::vector<std::string>& loaded = ctx.session.estimator_names();
  accepted(ctx, res, id, {{"driver", loaded[index_of_estimator(loaded, name)]}});
}

void post_policy(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"name"});
  const std::string name = body.string("name");
  accepted(ctx, res, ctx.session.set_policy(name), {{"policy", name}});
}

void post_sim(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"action", "value"});
  std::string action = body.string("action", {"pause", "resume", "step", "speed"});
  if (action == "pause") return accepted(ctx, res, ctx.session.pause());
  if (action == "resume") return accepted(ctx, res, ctx.session.resume());
  if (action == "step")
    return accepted(ctx, res, ctx.session.step(static_cast<int>(body.integer("value", 1, Limits::kStepTicksMax, 1))));
  if (!body.has("value")) throw HttpError(400, "value", "value: missing (the speed factor, 0.1 to 2)");
  accepted(ctx, res, ctx.session.set_speed(body.number("value", Limits::kSpeedMin, Limits::kSpeedMax, "x")));
}

void post_reset(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"seed"});
  std::optional<uint64_t> seed;
  if (body.has("seed")) seed = static_cast<uint64_t>(body.integer("seed", 0, (1LL << 53)));
  accepted(ctx, res, ctx.session.reset(seed));
}

void post_camera(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"name"});
  std::string name = body.string("name", render::camera_names());
  if (!ctx.video) throw HttpError(409, "name", "no renderer in this server");
  ctx.video->set_camera(name);
  json_reply(res, {{"ok", true}, {"camera", name}});
}

void post_scenario(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  nlohmann::json scenario;
  try {
    scenario = parse_json(req.body);
  } catch (const nlohmann::json::exception& e) {
    throw HttpError(400, "", std::string("malformed JSON: ") + e.what());
  }
  accepted(ctx, res, ctx.session.load_scenario(scenario));
}

// {"action": "start"} records what the live renderer shows; {"action": "stop"} finishes the MP4
// and answers where to download it (GET /api/recording.mp4).
void post_record(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"action"});
  std::string action = body.string("action", {"start", "stop"});
  if (!ctx.recorder || !ctx.video) throw HttpError(409, "action", "no renderer in this server: nothing to record");
  if (!ctx.video->failure().empty()) throw HttpError(409, "action", "no video to record: " + ctx.video->failure());
  try {
    if (action == "start") {
      ctx.recorder->start(ctx.video->options().width, ctx.video->options().height);
      json_reply(res, {{"ok", true}, {"recording", true}, {"time", ctx.session.status().scenario_time}});
      return;
    }
    video::FinishedRecording done = ctx.recorder->stop();
    nlohmann::json j = finished_json(done);
    j["ok"] = true;
    j["recording"] = false;
    json_reply(res, j);
  } catch (const video::RecorderBusy& e) {
    throw HttpError(409, "action", e.what());
  } catch (const video::VideoError& e) {
    // Start: the folder cannot be written or ffmpeg does not start; stop: the encoder failed.
    throw HttpError(action == "start" ? 503 : 500, "",
                    std::string("recording ") + (action == "start" ? "could not start: " : "failed: ") + e.what());
  }
}

// The last finished recording, streamed from its file (opened now: a newer one may replace it).
void get_recording(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  auto last = ctx.recorder ? ctx.recorder->last() : std::nullopt;
  if (!last) throw HttpError(404, "", "no finished recording yet: POST /api/record {\"action\": \"start\"}, then stop");
  if (!send_attachment(req, res, last->file, "set-inspector-recording-" + std::to_string(last->number) + ".mp4",
                       "video/mp4"))
    throw HttpError(404, "", "the recording's file is gone: " + last->file.string());
}

}  // namespace

const std::vector<Route>& routes() {
  static const std::string jump_summary = "{type: " + join(skill_names(), "|") + ", height?}: start a skill";
  static const std::vector<Route> core = {
      {"GET", "/api", get_api, "this list"},
      {"GET", "/api/state", get_state, "status, estimators, skills, cameras, video stats (503 until the first frame)"},
      {"GET", "/api/telemetry.csv", get_telemetry_csv, "the telemetry buffer as CSV (this episode)"},
      {"GET", "/api/scenario", get_scenario, "this episode as a scenario: seed and timed events"},
      {"POST", "/api/command", post_command, "{vx, vy, yaw_rate}: velocity command (m/s, m/s, rad/s)"},
      {"POST", "/api/jump", post_jump, jump_summary.c_str()},
      {"POST", "/api/push", post_push,
       "{dv (m/s) | force (N), direction: [x,y,z] | front|back|left|right|up, duration, frame: heading|world}"},
      {"POST", "/api/estimator", post_estimator, "{name}: the estimator that drives the policy"},
      {"POST", "/api/policy", post_policy,
       "{name}: the policy that drives (a new episode), one of /api/state policies"},
      {"POST", "/api/sim", post_sim, "{action: pause|resume|step|speed, value?}"},
      {"POST", "/api/reset", post_reset, "{seed?}: new episode"},
      {"POST", "/api/camera", post_camera, "{name: track|side|front|top|fixed}"},
      {"POST", "/api/scenario", post_scenario, "a scenario JSON: reset to its seed and play its events"},
      {"POST", "/api/record", post_record, "{action: start|stop}: record the live video to an MP4"},
      {"GET", "/api/recording.mp4", get_recording, "the last finished recording (404 until one exists)"},
  };
  static const std::vector<Route> table = [] {  // with the routes of their own files
    std::vector<Route> all = core;
    for (const auto* more : {&save_last_routes(), &report_routes(), &attention_routes(), &review_routes()})
      all.insert(all.end(), more->begin(), more->end());
    return all;
  }();
  return table;
}

}  // namespace set::web
