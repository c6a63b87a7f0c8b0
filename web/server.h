#pragma once
// The web inspector's HTTP server (cpp-httplib 0.11.4): REST routes (web/routes.cpp), the SSE
// telemetry stream, the MJPEG video stream and the dashboard's static files. It talks to the
// sim only through session::Session and to the renderer only through its frame slot.
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "engine/live/render/render_loop.h"
#include "engine/live/session/session.h"
#include "engine/live/video/last_seconds_saver.h"

namespace set::web {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                    // 0: any free port (tests)
  int max_stream_clients = 16;        // per stream kind (video, events); 503 beyond
  size_t max_body_bytes = 64 * 1024;  // request bodies; 413 beyond
  // A connection's read, write and keep-alive timeouts, s: short, so that a stalled client holds a
  // worker (or stop()) no longer.
  int timeout_seconds = 2;
  std::filesystem::path static_dir;   // web/static
  std::filesystem::path uplot_dir;    // node_modules/uplot/dist (may be absent)
  // POST /api/record: where the MP4s go (empty: a temporary folder removed at exit), the encoder
  // program, and the longest recording (s of video).
  std::filesystem::path recording_dir;
  std::string ffmpeg = "ffmpeg";
  double max_recording_seconds = 600;
  // "save the last 20 s": added to its render thread's and ffmpeg's niceness (0: as the server).
  int save_nice = video::LastSecondsOptions{}.nice;
  // GET /api/report: the folder `eval --suite paper --out DIR` wrote (or a folder of such folders:
  // the newest report.md is served); empty: the route answers 503 saying how to give one.
  std::filesystem::path reports_dir;
};

struct ServerContext;

// True if something accepts TCP connections on host:port (checked before binding: the library
// sets SO_REUSEPORT, so a second bind would silently succeed and share the port).
bool port_answers(const std::string& host, int port);

class Server {
 public:
  // video may be null (no renderer): /video.mjpg then answers 503 and /api/state says why.
  Server(session::Session& session, render::RenderLoop* video, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds; throws std::runtime_error if the port answers already or cannot be bound (the message
  // says whether the host is no address, or gives bind()'s reason). Returns the port.
  int bind();
  void listen();  // blocks until stop()
  void start();   // bind() if needed, then listen() on a thread of its own
  // Ends every stream (within ~0.1 s), closes the socket and joins the workers.
  void stop();
  int port() const { return port_; }
  bool uplot_available() const;
  // Where the record button's MP4s go ("" before the first recording or without a renderer).
  std::filesystem::path recorder_folder() const;
  // Where "save the last 20 s" puts its MP4s ("" before the first clip).
  std::filesystem::path save_last_folder() const;

 private:
  std::shared_ptr<ServerContext> context_;
  int port_ = -1;
  std::thread thread_;
};

}  // namespace set::web
