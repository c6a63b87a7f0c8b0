// Time travel: the review of the last 60 s (the sim paused, the video and the plots at a tick of
// the session's history), the timeline's markers, a direct re-render of a reviewed tick, and the
// fork that replays the episode up to a tick and goes on live from there.
#include <mutex>

#include "engine/live/render/renderer.h"
#include "web/json_body.h"
#include "web/server_context.h"

namespace set::web {

namespace {

nlohmann::json privileged_json(const Privileged& p) { return {{"h", p.h}, {"vx", p.vx}, {"vy", p.vy}, {"vz", p.vz}}; }

nlohmann::json marks_json(uint8_t marks) {
  nlohmann::json kinds = nlohmann::json::array();
  for (auto [bit, name] : {std::pair{session::kMarkSkill, "skill"},
                           {session::kMarkPush, "push"},
                           {session::kMarkEstimator, "estimator"},
                           {session::kMarkFall, "fall"},
                           {session::kMarkReport, "report"}})
    if (marks & bit) kinds.push_back(name);
  return kinds;
}

nlohmann::json span_json(const session::HistorySpan& span) {
  if (span.count == 0) return {{"from", nullptr}, {"to", nullptr}, {"ticks", 0}};
  return {{"from", span.from}, {"to", span.to}, {"ticks", span.count}};
}

// The state at one tick: exact doubles (a fork's state is compared with the original's bit for bit).
nlohmann::json frame_json(ServerContext& ctx, const session::HistoryFrame& f) {
  const std::vector<std::string>& names = ctx.session.estimator_names();
  nlohmann::json estimates = nlohmann::json::object();
  for (size_t i = 0; i < names.size() && i < f.estimates.size(); ++i)
    estimates[names[i]] = privileged_json(f.estimates[i]);
  return {{"t", f.time},
          {"episode", f.episode},
          {"truth", privileged_json(f.truth)},
          {"estimates", std::move(estimates)},
          {"driver", names.at(static_cast<size_t>(f.driver))},
          {"state", state_name(f.state)},
          {"skill_phase", f.skill_phase.data()},
          {"command", {{"vx", f.command.vx}, {"vy", f.command.vy}, {"yaw_rate", f.command.yaw_rate}}},
          {"reset_triggers", f.reset_triggers},
          {"marks", marks_json(f.marks)},
          {"mark_text", f.mark_text.data()},
          {"qpos", f.qpos}};
}

nlohmann::json review_json(ServerContext& ctx) {
  std::optional<session::HistoryFrame> f = ctx.session.reviewed();
  nlohmann::json j = span_json(ctx.session.review_span());
  j["reviewing"] = f.has_value();
  j["rate"] = ctx.session.history().rate();
  if (f) j["cursor"] = frame_json(ctx, *f);
  return j;
}

void get_review(ServerContext& ctx, const httplib::Request&, httplib::Response& res) {
  json_reply(res, review_json(ctx));
}

// {"t": s} goes to the tick nearest t, {"step": ±n} moves n ticks from the cursor (both: t, then
// n ticks from there); neither: the cursor stays (the newest tick when not reviewing yet).
void post_review(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"t", "step"});
  std::optional<double> t;
  if (body.has("t")) t = body.number("t", -1e9, 1e9, "s");
  const int step = static_cast<int>(body.integer("step", -100000, 100000, 0));
  ctx.session.review(t, step);
  json_reply(res, review_json(ctx));
}

void post_fork(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"t", "estimator"});
  double t = 0;
  if (body.has("t")) {
    t = body.number("t", -1e9, 1e9, "s");
  } else if (auto f = ctx.session.reviewed()) {
    t = f->time;
  } else {
    throw HttpError(400, "t", "t: missing (the scenario time to fork from; or review a tick first)");
  }
  const std::string estimator = body.has("estimator") ? body.string("estimator") : "";
  uint64_t id = 0;
  try {
    id = ctx.session.fork(t, estimator);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();  // the session's estimator check names its field "name"
    if (what.rfind("name:", 0) == 0) throw HttpError(400, "estimator", "estimator:" + what.substr(5));
    throw;
  }
  ctx.session.wait_applied(id, std::chrono::milliseconds(250));
  session::ForkProgress p = ctx.session.fork_progress();
  json_reply(res, {{"ok", true}, {"id", id}, {"until", p.until}, {"replaying", p.active}});
}

void get_timeline(ServerContext& ctx, const httplib::Request&, httplib::Response& res) {
  const uint64_t episode = ctx.session.status().episode;
  nlohmann::json markers = nlohmann::json::array();
  for (const session::HistoryMarker& m : ctx.session.history().markers(episode))
    markers.push_back({{"t", m.time}, {"kinds", marks_json(m.marks)}, {"text", m.text}});
  nlohmann::json j = span_json(ctx.session.history().span(episode));
  j["episode"] = episode;
  j["markers"] = std::move(markers);
  json_reply(res, j);
}

// The reviewed tick (or ?t=) rendered now by a renderer of its own, as the live video shows it:
// what the review's frames are checked against.
void get_review_frame(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  if (!ctx.video) throw HttpError(409, "", "no renderer in this server");
  session::HistoryFrame f;
  if (req.has_param("t")) {
    double t = 0;
    try {
      size_t used = 0;
      t = std::stod(req.get_param_value("t"), &used);
      if (used != req.get_param_value("t").size()) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw HttpError(400, "t", "t: not a number: '" + req.get_param_value("t") + "'");
    }
    f = ctx.session.history_at(t);  // 400 naming t outside the history
  } else if (auto reviewed = ctx.session.reviewed()) {
    f = std::move(*reviewed);
  } else {
    throw HttpError(409, "t", "not reviewing: give ?t= or POST /api/review first");
  }
  static std::mutex one_at_a_time;  // a GL context each: one render at a time
  std::lock_guard lock(one_at_a_time);
  std::vector<unsigned char> jpeg;
  try {
    render::Renderer renderer(ctx.session.model(), ctx.session.trunk_body(), ctx.video->options());
    session::PoseSnapshot pose{0, f.time, f.time, true, f.state, f.qpos};
    renderer.render(pose.qpos.data(), ctx.video->camera(), session::pose_overlay(pose), true, true);
    jpeg = renderer.encode_jpeg();
  } catch (const std::exception& e) {
    throw HttpError(503, "", std::string("could not render: ") + e.what());
  }
  res.set_header("X-Sim-Time", std::to_string(f.time));
  res.set_content(std::string(jpeg.begin(), jpeg.end()), "image/jpeg");
}

}  // namespace

nlohmann::json review_state_json(ServerContext& ctx) {
  session::SessionStatus st = ctx.session.status();
  session::ForkProgress p = ctx.session.fork_progress();
  nlohmann::json fork = {{"replaying", p.active}, {"finished", p.finished}};
  if (p.active || p.finished) {
    fork["until"] = p.until;
    fork["replayed"] = p.replayed;
    fork["wall_seconds"] = p.wall_seconds;
    fork["progress"] = p.until > 0 ? std::min(1.0, p.replayed / p.until) : 1.0;
  }
  if (p.finished) {
    fork["identical"] = p.identical;
    fork["driver"] = p.driver;
    fork["replay_rate"] = p.wall_seconds > 0 ? p.replayed / p.wall_seconds : 0.0;
  }
  return {{"review", {{"active", st.reviewing}, {"t", st.reviewing ? nlohmann::json(st.review_time) : nullptr}}},
          {"fork", std::move(fork)}};
}

const std::vector<Route>& review_routes() {
  static const std::vector<Route> table = {
      {"GET", "/api/review", get_review,
       "the history's span and, while reviewing, the state at the cursor: truth, every estimate, FSM state, skill "
       "phase"},
      {"POST", "/api/review", post_review, "{t?, step?}: pause and show the tick nearest t, moved step ticks"},
      {"GET", "/api/review/frame.jpg", get_review_frame,
       "the reviewed tick (or ?t=) rendered by a renderer of its own"},
      {"GET", "/api/timeline", get_timeline, "this episode's span in the history and its markers"},
      {"POST", "/api/fork", post_fork,
       "{t?, estimator?}: replay this episode up to t (default: the cursor), then run live with estimator driving"},
  };
  return table;
}

}  // namespace set::web
