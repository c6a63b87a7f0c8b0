#pragma once
// What the route handlers share (web/ internal).
// Engine headers (Eigen) come before httplib.h: it pulls in <resolv.h>, whose `_res` macro
// breaks Eigen's headers when they come after it.
// clang-format off
#include "web/server.h"
#include "engine/live/video/last_seconds_saver.h"
#include "engine/live/video/session_recorder.h"
#include <httplib.h>
// clang-format on

#include <atomic>
#include <memory>
#include <regex>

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
  // "Save the last 20 s": re-renders the session's state history into an MP4 (web/save_last_routes.cpp).
  std::unique_ptr<video::LastSecondsSaver> saver;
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
  const char* shown = nullptr;  // the path as GET /api lists it, when `path` is a pattern
};

// The REST table (web/routes.cpp), the streams (web/streams.cpp), static files (web/static_files.cpp).
const std::vector<Route>& routes();
const std::vector<Route>& save_last_routes();       // web/save_last_routes.cpp
const std::vector<Route>& report_routes();          // web/report_routes.cpp
const std::vector<Route>& attention_routes();       // web/attention_routes.cpp
const std::vector<Route>& review_routes();          // web/review_routes.cpp
nlohmann::json review_state_json(ServerContext& ctx);  // GET /api/state "review" and "fork"
nlohmann::json save_last_json(ServerContext& ctx);  // GET /api/state "save_last"
void stream_events(ServerContext& ctx, const httplib::Request& req, httplib::Response& res);
void stream_video(ServerContext& ctx, const httplib::Request& req, httplib::Response& res);
void serve_static(ServerContext& ctx, const httplib::Request& req, httplib::Response& res);

// The methods each served path takes, from the routes' patterns (web/method_check.cpp).
class RouteMethods {
 public:
  void add(const Route& route);
  // Those of every route whose pattern matches path (HEAD with GET), in order; none: no route serves it.
  std::vector<std::string> allowed(const std::string& path) const;

 private:
  std::vector<std::pair<std::regex, std::string>> routes_;
};
// The pre-routing check: 405 (with Allow) for a method the path's routes do not take, 404 for a
// method other than GET or HEAD on a path no route serves; Unhandled when the method is taken.
httplib::Server::HandlerResponse check_method(const RouteMethods& routes, const httplib::Request& req,
                                              httplib::Response& res);
// False when the library could not read the request line or headers (an unknown method, say):
// refuse_unread_request then answers 501 or the library's 4xx and ends the connection.
bool request_was_read(const httplib::Request& req);
void refuse_unread_request(const httplib::Request& req, httplib::Response& res);

// Request bodies (web/request_body.cpp). True when the request announces one (Content-Length > 0 or chunked).
bool has_body(const httplib::Request& req);
// Reads the body into `body` up to max_bytes. False when refused (res then holds the answer: 413
// over the limit, 400 cut off) and the rest is left unread.
bool read_body(const httplib::Request& req, const httplib::ContentReader& reader, size_t max_bytes, std::string& body,
               httplib::Response& res);
// Ends the connection once res (an answer with its body set) is written: for answers given while
// part of the request is still unread.
void close_after(httplib::Response& res);

// A JSON answer: {"error": message, "status": code, "field"?: name}.
void json_error(httplib::Response& res, int status, const std::string& message, const std::string& field = "");
void json_reply(httplib::Response& res, const nlohmann::json& body, int status = 200);
// Streams a file as a download (web/file_download.cpp), opened now: a newer file may replace it
// by name while it streams. A single byte range (the request's Range header) answers 206, one past
// the end 416. False (res untouched) if the file cannot be opened.
bool send_attachment(const httplib::Request& req, httplib::Response& res, const std::filesystem::path& file,
                     const std::string& download_name, const char* content_type);
// cpp-httplib 0.11.4 cuts every answer to the request's ranges, JSON errors included, and
// miscomputes a range past the end of streamed content: the server drops the library's ranges from
// each request, and send_attachment alone serves ranges, from the Range header.
void drop_library_ranges(const httplib::Request& req);

}  // namespace set::web
