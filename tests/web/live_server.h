#pragma once
// A live server for the web tests: a session, a small render loop and the HTTP server on an
// ephemeral loopback port, all stopped when it goes.
#include "common/paths.h"
#include "engine/live/render/render_loop.h"
#include "engine/live/session/session.h"
#include "web/server.h"

// After the engine headers (see web/server_context.h).
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <functional>
#include <thread>

namespace set::web::test {

using namespace std::chrono_literals;

struct Live {
  std::unique_ptr<session::Session> session;
  std::unique_ptr<render::RenderLoop> video;
  std::unique_ptr<Server> server;
  int port = 0;

  // tweak: changes the server's options before it is made (recording folder, ffmpeg program, ...).
  // session_tweak: changes the session's options and the policy before the session is made (skills).
  explicit Live(bool start_video = true, int max_viewers = 16, std::function<void(ServerOptions&)> tweak = {},
                std::function<void(session::SessionOptions&, PolicyConfig&)> session_tweak = {}) {
    EngineConfig engine = load_engine_config(project_root());
    PolicyConfig policy = policy_config_for(engine);
    session::SessionOptions session_options;
    if (session_tweak) session_tweak(session_options, policy);
    session = std::make_unique<session::Session>(engine, policy, std::vector<std::string>{"truth", "none", "set"},
                                                 std::move(session_options));
    render::RenderOptions ro;
    ro.width = 320, ro.height = 240;  // small: the tests check the protocol, not the picture
    video = std::make_unique<render::RenderLoop>(*session, ro, 30);
    ServerOptions so;
    so.port = 0;
    so.max_stream_clients = max_viewers;
    so.max_body_bytes = 4096;
    so.static_dir = project_root() / "web" / "static";
    so.uplot_dir = project_root() / "node_modules" / "uplot" / "dist";
    if (tweak) tweak(so);
    server = std::make_unique<Server>(*session, video.get(), so);
    port = server->bind();
    session->start();
    if (start_video) video->start();
    server->start();
  }
  ~Live() {
    server->stop();
    video->stop();
    session->stop();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(10, 0);
    c.set_connection_timeout(5, 0);
    return c;
  }
  nlohmann::json wait_state() const {
    auto c = client();
    for (auto give_up = std::chrono::steady_clock::now() + 30s; std::chrono::steady_clock::now() < give_up;
         std::this_thread::sleep_for(20ms)) {
      auto r = c.Get("/api/state");
      if (r && r->status == 200) return nlohmann::json::parse(r->body);
    }
    ADD_FAILURE() << "/api/state never answered 200";
    return {};
  }
};

}  // namespace set::web::test
