// The two live streams. Providers never touch MuJoCo: they wait (≤ 100 ms) on the session's
// condition variables, write what is new, and end when the server stops or the client leaves.
#include <chrono>
#include <thread>

#include "web/server_context.h"
#include "web/telemetry_format.h"

namespace set::web {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kWait = 100ms;        // the longest a provider blocks (bounds stop())
constexpr auto kHeartbeat = 1000ms;  // something is written at least this often (notices gone clients)
constexpr auto kBatch = 40ms;        // SSE: rows are gathered this long into one message (25 messages/s)
constexpr const char* kBoundary = "setframe";

// Counts a stream client in; false (and a 503 answer) when the cap is reached.
bool admit(std::atomic<int>& clients, int cap, httplib::Response& res, const char* what) {
  if (clients.fetch_add(1) >= cap) {
    --clients;
    res.set_header("Retry-After", "5");
    json_error(res, 503, std::string("too many ") + what + " viewers (at most " + std::to_string(cap) + ")");
    return false;
  }
  return true;
}

}  // namespace

void stream_events(ServerContext& ctx, const httplib::Request&, httplib::Response& res) {
  if (!admit(ctx.event_clients, ctx.options.max_stream_clients, res, "telemetry")) return;
  session::Session& session = ctx.session;
  // A new client first gets the last 2 s of rows, so its plots start full.
  uint64_t newest = session.status().last_sample;
  uint64_t last = newest > 100 ? newest - 100 : 0;
  auto last_write = Clock::now() - kHeartbeat;
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  // Exactly "text/event-stream": with a charset parameter the library would gzip the stream.
  res.set_chunked_content_provider(
      "text/event-stream",
      [&ctx, &session, last, last_write](size_t, httplib::DataSink& sink) mutable {
        try {
          if (ctx.stopping) return false;
          uint64_t seq = session.wait_samples(last, kWait);
          if (ctx.stopping) return false;
          auto now = Clock::now();
          if (seq > last) {
            if (now - last_write < kBatch) std::this_thread::sleep_for(kBatch - (now - last_write));
            auto rows = session.samples_after(last, 500);
            if (!rows.empty()) {
              std::string msg = sse_message(rows, session.estimator_names());
              if (!sink.write(msg.data(), msg.size())) return false;
              last = rows.back().seq;
              last_write = Clock::now();
              return true;
            }
            last = seq;  // rows were cleared by a reset: start after them
          }
          if (now - last_write >= kHeartbeat) {
            static const std::string ping = ": ping\n\n";
            if (!sink.write(ping.data(), ping.size())) return false;
            last_write = now;
          }
          return true;
        } catch (...) {
          return false;  // never throw into the library's writer
        }
      },
      [&ctx](bool) { --ctx.event_clients; });
}

void stream_video(ServerContext& ctx, const httplib::Request&, httplib::Response& res) {
  render::RenderLoop* video = ctx.video;
  if (!video || (video->ready() && !video->failure().empty())) {
    json_error(res, 503,
               "video unavailable: " + (video ? video->failure() : std::string("no renderer in this server")));
    return;
  }
  if (!admit(ctx.video_clients, ctx.options.max_stream_clients, res, "video")) return;
  video->add_viewer();
  render::FrameSlot& frames = video->frames();
  uint64_t last = 0;
  bool opened = false;
  auto last_write = Clock::now();
  res.set_header("Cache-Control", "no-cache, no-store");
  res.set_header("Pragma", "no-cache");
  res.set_content_provider(
      std::string("multipart/x-mixed-replace; boundary=") + kBoundary,
      [&ctx, &frames, last, opened, last_write](size_t, httplib::DataSink& sink) mutable {
        try {
          if (ctx.stopping) return false;
          if (!opened) {  // the leading boundary: some parsers (ffmpeg, gstreamer) need it
            std::string first = std::string("--") + kBoundary + "\r\n";
            if (!sink.write(first.data(), first.size())) return false;
            opened = true;
          }
          auto frame = frames.wait_newer(last, kWait);
          if (ctx.stopping) return false;
          if (!frame) {
            // Paused or idle: send the latest frame again now and then, so a new tab shows a
            // picture and a vanished client is noticed.
            if (Clock::now() - last_write < kHeartbeat) return true;
            frame = frames.latest();
            if (!frame) return true;
          }
          char header[256];
          int n = std::snprintf(header, sizeof header,
                                "Content-Type: image/jpeg\r\nContent-Length: %zu\r\nX-Frame-Seq: %llu\r\n"
                                "X-Sim-Time: %.4f\r\nX-Camera: %s\r\n\r\n",
                                frame->jpeg.size(), static_cast<unsigned long long>(frame->seq), frame->sim_time,
                                frame->camera.c_str());
          if (!sink.write(header, static_cast<size_t>(n))) return false;
          if (!sink.write(reinterpret_cast<const char*>(frame->jpeg.data()), frame->jpeg.size())) return false;
          // The boundary right after the frame: browsers show a part only once the next boundary came.
          std::string boundary = std::string("\r\n--") + kBoundary + "\r\n";
          if (!sink.write(boundary.data(), boundary.size())) return false;
          last = frame->seq;
          last_write = Clock::now();
          return true;
        } catch (...) {
          return false;
        }
      },
      [&ctx, video](bool) {
        video->remove_viewer();
        --ctx.video_clients;
      });
}

}  // namespace set::web
