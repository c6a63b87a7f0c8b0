// "Save the last 20 s": POST /api/save_last re-renders the session's recent states into an MP4 off
// the sim thread (engine/live/video/last_seconds_saver.h) and answers at once; GET /api/state
// "save_last" follows it; GET /api/last.mp4 downloads the finished clip.
#include <cmath>

#include "engine/live/render/renderer.h"
#include "web/json_body.h"
#include "web/server_context.h"

namespace set::web {

namespace {

constexpr double kDefaultSeconds = 20;  // the dashboard's button

std::string clip_url(uint64_t number) { return "/api/last.mp4?n=" + std::to_string(number); }

nlohmann::json clip_json(const video::SavedClip& c) {
  return {{"number", c.number},       {"frames", c.frames},
          {"duration", c.duration},   {"bytes", c.bytes},
          {"width", c.width},         {"height", c.height},
          {"camera", c.camera},       {"render_seconds", std::round(c.render_seconds * 100) / 100},
          {"url", clip_url(c.number)}};
}

// {"seconds": 0.1..60 (default 20; fewer if less is buffered), "width", "height" (default: the
// live video's), "camera" (default: the live one), "overlay": true|false (default true)}.
void post_save_last(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  JsonBody body(req.body, {"seconds", "width", "height", "camera", "overlay"});
  const session::StateHistory& history = ctx.session.history();
  video::SaveLastRequest r;
  r.seconds = body.number("seconds", 0.1, history.max_seconds(), "s", std::min(kDefaultSeconds, history.max_seconds()));
  const int live_w = ctx.video ? ctx.video->options().width : 640,
            live_h = ctx.video ? ctx.video->options().height : 480;
  r.width = static_cast<int>(body.integer("width", 16, 1920, live_w));
  r.height = static_cast<int>(body.integer("height", 16, 1080, live_h));
  if (r.width % 2)
    throw HttpError(400, "width", "width: must be even (H.264 in yuv420p), got " + std::to_string(r.width));
  if (r.height % 2)
    throw HttpError(400, "height", "height: must be even (H.264 in yuv420p), got " + std::to_string(r.height));
  r.camera = body.string("camera", render::camera_names(), ctx.video ? ctx.video->camera() : "track");
  if (body.has("overlay")) {
    if (!body.json()["overlay"].is_boolean()) throw HttpError(400, "overlay", "overlay: must be true or false");
    r.overlay = body.json()["overlay"].get<bool>();
  }
  if (!ctx.video) throw HttpError(409, "", "no renderer in this server: nothing to render");
  if (ctx.video->ready() && !ctx.video->failure().empty())
    throw HttpError(409, "", "no off-screen renderer: " + ctx.video->failure());
  try {
    video::SaveJob job = ctx.saver->start(r);
    json_reply(res,
               {{"ok", true},
                {"saving", true},
                {"number", job.number},
                {"frames", job.frames},
                {"duration", job.duration},
                {"from", job.from},
                {"to", job.to},
                {"width", r.width},
                {"height", r.height},
                {"camera", r.camera},
                {"url", clip_url(job.number)}},
               202);
  } catch (const video::RecorderBusy& e) {
    throw HttpError(409, "", e.what());
  } catch (const video::VideoError& e) {
    throw HttpError(503, "", std::string("saving the last seconds could not start: ") + e.what());
  }
}

void get_last_mp4(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  auto last = ctx.saver->last();
  if (!last) {
    bool busy = ctx.saver->status().busy;
    throw HttpError(404, "",
                    busy ? "the first clip is still being made: see GET /api/state \"save_last\""
                         : "no clip yet: POST /api/save_last {\"seconds\": 20}");
  }
  if (!send_attachment(req, res, last->file, "set-inspector-last-" + std::to_string(last->number) + ".mp4", "video/mp4"))
    throw HttpError(404, "", "the clip's file is gone: " + last->file.string());
}

}  // namespace

nlohmann::json save_last_json(ServerContext& ctx) {
  const session::StateHistory& history = ctx.session.history();
  const bool renderer = ctx.video && (!ctx.video->ready() || ctx.video->failure().empty());
  video::SaveLastStatus s = ctx.saver->status();
  nlohmann::json j = {{"available", renderer},
                      {"busy", s.busy},
                      {"buffered", std::round(history.buffered_seconds() * 100) / 100},
                      {"max_seconds", history.max_seconds()},
                      {"default_seconds", std::min(kDefaultSeconds, history.max_seconds())},
                      {"fps", video::clip_fps(history.rate())}};
  if (s.busy) {
    j["number"] = s.number;
    j["frames_done"] = s.done;
    j["frames_total"] = s.total;
  }
  if (!s.error.empty()) j["error"] = s.error;
  if (s.last) j["last"] = clip_json(*s.last);
  return j;
}

const std::vector<Route>& save_last_routes() {
  static const std::vector<Route> table = {
      {"POST", "/api/save_last", post_save_last,
       "{seconds?, width?, height?, camera?, overlay?}: re-render the last seconds (default 20, up to 60) into an MP4"},
      {"GET", "/api/last.mp4", get_last_mp4, "the last clip POST /api/save_last made (404 until one exists)"},
  };
  return table;
}

}  // namespace set::web
