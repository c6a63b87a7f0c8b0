#include "web/server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "web/http_error.h"
#include "web/server_context.h"

namespace set::web {

void json_reply(httplib::Response& res, const nlohmann::json& body, int status) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void json_error(httplib::Response& res, int status, const std::string& message, const std::string& field) {
  nlohmann::json body = {{"error", message}, {"status", status}};
  if (!field.empty()) body["field"] = field;
  // Messages may quote what the client sent; dump() replaces invalid UTF-8 instead of throwing.
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
}

bool port_answers(const std::string& host, int port) {
  addrinfo hints{}, *found = nullptr;
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  std::string service = std::to_string(port);
  if (getaddrinfo(host.c_str(), service.c_str(), &hints, &found) != 0) return false;
  bool answers = false;
  for (addrinfo* a = found; a && !answers; a = a->ai_next) {
    int fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) continue;
    int rc = connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc == 0) {
      answers = true;
    } else if (errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      if (poll(&p, 1, 500) == 1) {
        int err = 0;
        socklen_t len = sizeof err;
        getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
        answers = err == 0;
      }
    }
    close(fd);
  }
  freeaddrinfo(found);
  return answers;
}

Server::Server(session::Session& session, render::RenderLoop* video, ServerOptions options)
    : context_(std::make_shared<ServerContext>(session, video, std::move(options))) {
  ServerContext& ctx = *context_;
  httplib::Server& http = ctx.http;
  if (video) {
    video::SessionRecorderOptions ro;
    ro.dir = ctx.options.recording_dir;
    ro.live.ffmpeg = ctx.options.ffmpeg;
    ro.live.max_seconds = ctx.options.max_recording_seconds;
    ro.live.fps = 30;
    ctx.recorder = std::make_unique<video::SessionRecorder>(ro);
    video->set_sink(ctx.recorder.get());
  }
  video::LastSecondsOptions lo;
  lo.dir = ctx.options.recording_dir;
  lo.ffmpeg = ctx.options.ffmpeg;
  lo.nice = ctx.options.save_nice;
  ctx.saver = std::make_unique<video::LastSecondsSaver>(session, lo);
  // Every open connection holds a worker: one per stream client of each kind, plus room for REST.
  size_t workers = static_cast<size_t>(2 * ctx.options.max_stream_clients + 8);
  http.new_task_queue = [workers] { return new httplib::ThreadPool(workers); };
  // SO_REUSEADDR only: without the library's SO_REUSEPORT a second server on this port fails to bind.
  // Note: accepted sockets are not close-on-exec in 0.11.4; a child process (ffmpeg for recordings)
  // must be started so that it inherits none of them (close every fd above 2 in the child).
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    fcntl(sock, F_SETFD, FD_CLOEXEC);
  });
  // Request bodies are read by read_body (web/request_body.cpp), which holds chunked ones to
  // max_body_bytes too; the library's payload limit is left unset.
  http.set_keep_alive_max_count(10);
  http.set_keep_alive_timeout(ctx.options.timeout_seconds);
  http.set_read_timeout(ctx.options.timeout_seconds, 0);
  http.set_write_timeout(ctx.options.timeout_seconds, 0);
  http.set_tcp_nodelay(true);

  // Every request the library has read passes here before its body is read.
  auto methods = std::make_shared<RouteMethods>();
  http.set_pre_routing_handler([methods](const httplib::Request& req, httplib::Response& res) {
    drop_library_ranges(req);
    return check_method(*methods, req, res);
  });
  // The library's own errors (404, 416, a request it could not read) and 5xx: always a JSON body.
  http.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
        drop_library_ranges(req);
        if (!res.body.empty() || res.content_provider_) return httplib::Server::HandlerResponse::Unhandled;
        if (!request_was_read(req)) {
          refuse_unread_request(req, res);
          return httplib::Server::HandlerResponse::Handled;
        }
        std::string message = res.status == 404   ? "no such resource: " + req.path
                              : res.status == 416 ? "range not satisfiable: " + req.get_header_value("Range")
                              : res.status >= 500 ? "server error"
                                                  : "bad request";
        json_error(res, res.status, message);
        return httplib::Server::HandlerResponse::Handled;
      }));
  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = std::string("internal error: ") + e.what();
    } catch (...) {
    }
    json_error(res, 500, what);
  });
  // Every answer passes here just before it is written: POSTs are counted, whoever answered them.
  std::weak_ptr<ServerContext> weak = context_;
  http.set_post_routing_handler([weak](const httplib::Request& req, httplib::Response& res) {
    if (res.get_header_value("Connection") == "close") res.headers.erase("Keep-Alive");
    auto ctx = weak.lock();
    if (!ctx || req.method != "POST") return;
    if (res.status >= 500)
      ++ctx->posts_failed;
    else if (res.status >= 400)
      ++ctx->posts_refused;
    else
      ++(res.get_header_value("X-Request-Applied") == "0" ? ctx->posts_pending : ctx->posts_applied);
  });

  auto run = [](ServerContext& ctx, Handler h, const httplib::Request& req, httplib::Response& res) {
    try {
      h(ctx, req, res);
    } catch (const HttpError& e) {
      json_error(res, e.status, e.what(), e.field);
    } catch (const Unavailable& e) {
      json_error(res, 409, e.what());
    } catch (const std::invalid_argument& e) {
      // The session's checks start with the field's name: "vx: 5 is outside [-1, 2] m/s".
      std::string what = e.what();
      auto colon = what.find(':');
      std::string field = colon != std::string::npos && what.find(' ') > colon ? what.substr(0, colon) : "";
      json_error(res, 400, what, field);
    } catch (const std::exception& e) {
      json_error(res, 500, std::string("internal error: ") + e.what());
    }
  };
  auto get = [weak, run](Handler h) {
    return [weak, run, h](const httplib::Request& req, httplib::Response& res) {
      if (auto ctx = weak.lock()) run(*ctx, h, req, res);
    };
  };
  auto post = [weak, run](Handler h) {
    return [weak, run, h](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
      auto ctx = weak.lock();
      if (!ctx) return;
      httplib::Request with_body = req;
      if (read_body(req, reader, ctx->options.max_body_bytes, with_body.body, res)) run(*ctx, h, with_body, res);
    };
  };
  // Streams and REST first (the library matches in registration order), static files last.
  std::vector<Route> served = {{"GET", "/events", &stream_events, "SSE telemetry"},
                               {"GET", "/video.mjpg", &stream_video, "MJPEG video"}};
  served.insert(served.end(), routes().begin(), routes().end());
  for (const Route& r : served) {
    if (std::string(r.method) == "GET")
      http.Get(r.path, get(r.handler));
    else
      http.Post(r.path, post(r.handler));
    methods->add(r);
  }
  http.Get(R"(/(.*))", get(&serve_static));
}

Server::~Server() {
  stop();
  if (context_->video) context_->video->set_sink(nullptr);  // before the recorder goes
  context_->recorder.reset();
  context_->saver.reset();  // cancels a clip being rendered and joins its thread
}

int Server::bind() {
  if (port_ > 0) return port_;
  ServerContext& ctx = *context_;
  if (ctx.options.port > 0 && port_answers(ctx.options.host, ctx.options.port))
    throw std::runtime_error("port " + std::to_string(ctx.options.port) + " on " + ctx.options.host +
                             " already answers: another server runs there (choose one with --port)");
  const std::string where = ctx.options.host + ":" + std::to_string(ctx.options.port);
  addrinfo hints{}, *found = nullptr;
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  if (int rc = getaddrinfo(ctx.options.host.c_str(), nullptr, &hints, &found); rc != 0)
    throw std::runtime_error("cannot bind " + where + ": '" + ctx.options.host +
                             "' is not an IP address or a known host name (" + gai_strerror(rc) + ")");
  freeaddrinfo(found);
  errno = 0;
  if (ctx.options.port == 0) {
    port_ = ctx.http.bind_to_any_port(ctx.options.host);
  } else {
    port_ = ctx.http.bind_to_port(ctx.options.host, ctx.options.port) ? ctx.options.port : -1;
  }
  if (port_ <= 0) {
    const int err = errno;  // bind()'s, e.g. "Cannot assign requested address" for an address not on this machine
    throw std::runtime_error("cannot bind " + where + (err ? std::string(": ") + std::strerror(err) : ""));
  }
  return port_;
}

void Server::listen() {
  bind();
  context_->http.listen_after_bind();
}

void Server::start() {
  bind();
  thread_ = std::thread([this] { context_->http.listen_after_bind(); });
  // stop() is a no-op until the library marks itself running, so wait for that here.
  for (int i = 0; i < 500 && !context_->http.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

void Server::stop() {
  context_->stopping = true;  // stream providers end at their next wake (≤ 100 ms)
  context_->http.stop();
  if (thread_.joinable()) thread_.join();
}

bool Server::uplot_available() const {
  return std::filesystem::is_regular_file(context_->options.uplot_dir / "uPlot.iife.min.js");
}

}  // namespace set::web

namespace set::web {

std::filesystem::path Server::recorder_folder() const {
  return context_->recorder ? context_->recorder->folder_in_use() : std::filesystem::path();
}

std::filesystem::path Server::save_last_folder() const { return context_->saver->folder_in_use(); }

}  // namespace set::web
