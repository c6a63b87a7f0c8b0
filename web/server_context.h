#pragma once
// What the route handlers share (web/ internal).
// Engine headers (Eigen) come before httplib.h: it pulls in <resolv.h>, whose `_res` macro
// breaks Eigen's headers when they come after it.
// clang-format off
#include "web/server.h"
#include "engine/video/session_recorder.h"
#include <httplib.h>
// clang-format on

#include <atomic>
#include <memory>

namespace set::web {

struct ServerContext {
  session::Session& session;
  render::RenderLoop* video;
  ServerOptions options;
  httplib::Server http;
  std::atomic<int> video_clients{0}, event_clients{0};
  std::atomic<bool> stopping{false};
  // The record button's recorder; null without a renderer (POST /api/record then answers 409).
  std::unique_ptr<video::SessionRecorder> recorder;
  // What became of the POSTs so far (GET /api/state "requests"): answered 2xx and applied at a
  // tick boundary, 2xx but still queued at the answer, refused (4xx) and failed (5xx).
  std::atomic<uint64_t> posts_applied{0}, posts_pending{0}, posts_refused{0}, posts_failed{0};

  ServerContext(session::Session& s, render::RenderLoop* v, ServerOptions o)
      : session(s), video(v), options(std::move(o)) {}
};

using Handler = void (*)(ServerContext& ctx, const httplib::Request& req, httplib::Response& res);

struct Route {
  const char* method;  // GET | POST
  const char* path;
  Handler handler;
  const char* summary;
};

// The REST table (web/routes.cpp), the streams (web/streams.cpp), static files (web/static_files.cpp).
const std::vector<Route>& routes();
void stream_events(ServerContext& ctx, const httplib::Request& req, httplib::Response& res);
void stream_video(ServerContext& ctx, const httplib::Request& req, httplib::Response& res);
void serve_static(ServerContext& ctx, const httplib::Request& req, httplib::Response& res);

// A JSON answer: {"error": message, "status": code, "field"?: name}.
void json_error(httplib::Response& res, int status, const std::string& message, const std::string& field = "");
void json_reply(httplib::Response& res, const nlohmann::json& body, int status = 200);

}  // namespace set::web
