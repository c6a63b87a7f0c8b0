#pragma once
// A live server for the web tests: a session, a small render loop and the HTTP server on an
// ephemeral loopback port, all stopped when it goes.
#include "common/paths.h"
#include "tests/live/video_support.h"
#include "engine/live/render/render_loop.h"
#include "engine/live/session/session.h"
#include "web/server.h"

// After the engine headers (see web/server_context.h).
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace set::web::test {

using namespace std::chrono_literals;

// A count that threads raise and a test waits on, without polling.
class CountLatch {
 public:
  void add() {
    {
      std::lock_guard lock(mutex_);
      ++count_;
    }
    changed_.notify_all();
  }
  // True once the count reaches n; false after limit.
  bool wait_for(int n, std::chrono::milliseconds limit) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, limit, [&] { return count_ >= n; });
  }
  int count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int count_ = 0;
};

// An HTTP answer with a JSON body (a null body when the request failed).
struct Answer {
  int status = 0;
  nlohmann::json body;
};

// Checks done() after each telemetry row the session's sim writes (Session::wait_samples): true
// once it holds, false when limit passes first.
inline bool wait_for(const session::Session& session, const std::function<bool()>& done,
                     std::chrono::milliseconds limit) {
  const auto give_up = std::chrono::steady_clock::now() + limit;
  for (uint64_t seq = 0; !done();) {
    if (std::chrono::steady_clock::now() >= give_up) return false;
    seq = session.wait_samples(seq, 100ms);
  }
  return true;
}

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
  bool wait_for(const std::function<bool()>& done, std::chrono::milliseconds limit) const {
    return test::wait_for(*session, done, limit);
  }
  bool wait_scenario_time(double t, std::chrono::milliseconds limit = 60s) const {
    return wait_for([&] { return session->status().scenario_time >= t; }, limit);
  }
  Answer post(const std::string& path, const std::string& body) const {
    auto c = client();
    auto r = c.Post(path.c_str(), body, "application/json");
    if (!r) return {};
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json") << path;
    return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
  }
  Answer get(const std::string& path) const {
    auto c = client();
    auto r = c.Get(path.c_str());
    if (!r) return {};
    return {r->status, nlohmann::json::parse(r->body, nullptr, false)};
  }
  // GET path's JSON body when it answers 200, else null.
  nlohmann::json get_json(const std::string& path) const {
    Answer a = get(path);
    return a.status == 200 ? a.body : nlohmann::json{};
  }
  // /api/state once it answers 200 (from the sim's first telemetry row on).
  nlohmann::json wait_state() const {
    nlohmann::json state;
    if (!wait_for([&] { return !(state = get_json("/api/state")).is_null(); }, 30s))
      ADD_FAILURE() << "/api/state never answered 200";
    return state;
  }
};

// Downloads url (an MP4 the server hands out as an attachment) into file and probes it.
inline nlohmann::json probe_download(const Live& live, const std::string& url, const std::filesystem::path& file,
                                     size_t expected_bytes) {
  auto c = live.client();
  auto mp4 = c.Get(url.c_str());
  if (!mp4 || mp4->status != 200) {
    ADD_FAILURE() << url << " answered " << (mp4 ? mp4->status : 0);
    return {};
  }
  EXPECT_EQ(mp4->get_header_value("Content-Type"), "video/mp4");
  EXPECT_NE(mp4->get_header_value("Content-Disposition").find("attachment"), std::string::npos);
  EXPECT_EQ(mp4->body.size(), expected_bytes);
  std::ofstream(file, std::ios::binary) << mp4->body;
  return set::video::test::probe(file);
}

// An H.264 yuv420p MP4 of width x height and frames frames, its index before its data
// (+faststart: it plays while it downloads).
inline void expect_playable_mp4(const nlohmann::json& probe, const std::filesystem::path& file, int width, int height,
                                long frames) {
  set::video::test::expect_h264_yuv420p(probe, width, height);
  EXPECT_EQ(std::stol(probe["streams"][0]["nb_read_frames"].get<std::string>()), frames);
  set::video::test::expect_index_before_data(file);
}

}  // namespace set::web::test
