// The server's HTTP rules, over a session that never runs (no sim thread, no renderer): request
// bodies held to the limit however they are sent, the methods each route takes, Range on the
// downloads only, a clear message for an address that cannot be bound, and a bare estimator name
// answered as the loaded variant it drives with.
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>

#include "common/paths.h"
#include "engine/live/session/session.h"
#include "engine/robot/estimator_factory.h"
#include "web/server_context.h"

// After the engine headers (see web/server_context.h).
#include <gtest/gtest.h>

namespace set::web {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr size_t kMaxBody = 4096;
// The idle server's connection timeouts (read, write, keep-alive) are far longer than send_raw()
// waits for an answer, its hang guard: an answer that comes at all did not wait for the rest of a
// request or for a timeout to end the connection.
constexpr int kServerTimeoutSeconds = 120;
constexpr auto kHangGuard = 20s;
static_assert(kHangGuard < std::chrono::seconds(kServerTimeoutSeconds));

// A server on an ephemeral loopback port over a session that is never started.
struct IdleServer {
  std::unique_ptr<session::Session> session;
  std::unique_ptr<Server> server;
  int port = 0;

  explicit IdleServer(const std::vector<std::string>& estimators = {"truth", "none"},
                      session::Session::EstimatorFactory factory = {}) {
    EngineConfig engine = load_engine_config(project_root());
    session = std::make_unique<session::Session>(engine, policy_config_for(engine), estimators,
                                                 session::SessionOptions{}, std::move(factory));
    ServerOptions so;
    so.port = 0;
    so.max_body_bytes = kMaxBody;
    so.timeout_seconds = kServerTimeoutSeconds;
    so.static_dir = project_root() / "web" / "static";
    server = std::make_unique<Server>(*session, nullptr, so);
    port = server->bind();
    server->start();
  }
  ~IdleServer() { server->stop(); }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(10, 0);
    return c;
  }
};

// What came back on one raw connection: the bytes, and whether the server closed it.
struct RawAnswer {
  std::string text;
  bool closed = false;

  int status() const { return text.size() > 12 ? std::atoi(text.c_str() + 9) : 0; }
  std::string header(const std::string& name) const {
    const std::string key = "\r\n" + name + ": ";
    const size_t k = text.find(key);
    if (k == std::string::npos || k > text.find("\r\n\r\n")) return "";
    return text.substr(k + key.size(), text.find("\r\n", k + key.size()) - k - key.size());
  }
  json body() const {
    const size_t start = text.find("\r\n\r\n");
    return start == std::string::npos ? json() : json::parse(text.substr(start + 4), nullptr, false);
  }
};

// Sends `request` on a new connection, then reads until the server closes it or `limit` passes
// (closed is false then: the server kept the connection open).
RawAnswer send_raw(int port, const std::string& request, std::chrono::milliseconds limit = kHangGuard) {
  RawAnswer answer;
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ADD_FAILURE() << "cannot connect to port " << port;
    if (fd >= 0) close(fd);
    return answer;
  }
  const auto t0 = Clock::now();
  for (size_t sent = 0; sent < request.size();) {
    ssize_t n = send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may close before all is sent
    sent += static_cast<size_t>(n);
  }
  const auto give_up = t0 + limit;
  char buf[4096];
  while (!answer.closed) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(give_up - Clock::now()).count();
    pollfd p{fd, POLLIN, 0};
    if (left <= 0 || poll(&p, 1, static_cast<int>(left)) != 1) break;
    ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0)
      answer.closed = true;  // 0: closed; < 0: reset (the server left part of the request unread)
    else
      answer.text.append(buf, static_cast<size_t>(n));
  }
  close(fd);
  return answer;
}

std::string chunk(const std::string& data) {
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", data.size());
  return size + data + "\r\n";
}

void expect_json_error(const RawAnswer& a, int status) {
  EXPECT_EQ(a.status(), status) << a.text.substr(0, 300);
  EXPECT_EQ(a.header("Content-Type"), "application/json") << a.text.substr(0, 300);
  json j = a.body();
  EXPECT_TRUE(j.is_object() && j.contains("error")) << a.text.substr(0, 300);
  EXPECT_EQ(j.value("status", 0), status);
}

TEST(RequestBodies, AChunkedBodyOverTheLimitIs413AsSoonAsItCrossesTheLimit) {
  IdleServer idle;
  // 8 kB of a body that never ends: the answer cannot wait for the rest.
  std::string request =
      "POST /api/command HTTP/1.1\r\nHost: test\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n";
  for (int k = 0; k < 8; ++k) request += chunk(std::string(1024, ' '));
  RawAnswer a = send_raw(idle.port, request);
  expect_json_error(a, 413);
  EXPECT_NE(a.body().value("error", "").find("too large"), std::string::npos) << a.text;
  EXPECT_TRUE(a.closed) << "the rest of the body is left unread: the connection ends before the body does";
  auto c = idle.client();
  auto api = c.Get("/api");
  ASSERT_TRUE(api);
  EXPECT_EQ(api->status, 200) << "the server keeps serving";
}

TEST(RequestBodies, AContentLengthOverTheLimitIs413BeforeAByteOfTheBodyIsRead) {
  IdleServer idle;
  RawAnswer a = send_raw(idle.port,
                         "POST /api/command HTTP/1.1\r\nHost: test\r\nContent-Type: application/json\r\n"
                         "Content-Length: 200000000\r\n\r\n{\"vx\": ");
  expect_json_error(a, 413);
  EXPECT_TRUE(a.closed) << "answered without waiting for the 200 MB";
}

TEST(RequestBodies, BodiesWithinTheLimitAreReadHoweverTheyAreSent) {
  IdleServer idle;
  RawAnswer a = send_raw(idle.port,
                         "POST /api/command HTTP/1.1\r\nHost: test\r\nContent-Type: application/json\r\n"
                         "Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n" +
                             chunk(R"({"vx": )") + chunk("0.1}") + "0\r\n\r\n");
  EXPECT_EQ(a.status(), 200) << a.text;
  EXPECT_TRUE(a.body().value("ok", false)) << a.text;
  // Neither Content-Length nor chunked: no body (RFC 9112 6.3), answered at once.
  a = send_raw(idle.port, "POST /api/reset HTTP/1.1\r\nHost: test\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(a.status(), 200) << a.text;
  EXPECT_TRUE(a.closed) << "answered without waiting for a body";
  auto c = idle.client();
  auto r = c.Post("/api/command", R"({"vx": 0.1, "pad": ")" + std::string(kMaxBody - 40, 'x') + "\"}",
                  "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << "read whole (an unknown field), not refused for its size: " << r->body;
}

TEST(Methods, AMethodTheRouteDoesNotTakeIs405WithAllowAndAJsonBody) {
  IdleServer idle;
  auto c = idle.client();
  auto check = [](const httplib::Result& r, const std::string& allow, const char* what) {
    ASSERT_TRUE(r) << what;
    EXPECT_EQ(r->status, 405) << what << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Allow"), allow) << what;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json") << what;
    json j = json::parse(r->body, nullptr, false);
    EXPECT_TRUE(j.is_object() && j.contains("error")) << what << ": " << r->body;
  };
  check(c.Put("/api/state", "{}", "application/json"), "GET, HEAD", "PUT /api/state");
  check(c.Post("/api/state", "{}", "application/json"), "GET, HEAD", "POST /api/state");
  check(c.Delete("/api/command"), "POST", "DELETE /api/command");
  check(c.Get("/api/command"), "POST", "GET /api/command");
  check(c.Patch("/api/scenario", "{}", "application/json"), "GET, HEAD, POST", "PATCH /api/scenario");
  check(c.Options("/api"), "GET, HEAD", "OPTIONS /api");
  check(c.Put("/events", "{}", "application/json"), "GET, HEAD", "PUT /events");
  check(c.Delete("/api/report/fig.png"), "GET, HEAD", "DELETE /api/report/<name>.png");
  auto r = c.Put("/api/nothing", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_TRUE(json::parse(r->body, nullptr, false).contains("error")) << r->body;
  r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << "static files still take GET";
}

TEST(Methods, A405OrUnknownMethodIsAnsweredAtOnceWithoutWaitingForTheBody) {
  IdleServer idle;
  // PUT without Content-Length: the library would read a body until its read timeout.
  RawAnswer a = send_raw(idle.port, "PUT /api/state HTTP/1.1\r\nHost: test\r\nConnection: close\r\n\r\n");
  expect_json_error(a, 405);
  EXPECT_EQ(a.header("Allow"), "GET, HEAD");
  EXPECT_TRUE(a.closed);
  // A body the route will not take is left unread: the connection ends after the answer.
  a = send_raw(idle.port, "DELETE /api/command HTTP/1.1\r\nHost: test\r\nContent-Length: 100000\r\n\r\n{}");
  expect_json_error(a, 405);
  EXPECT_TRUE(a.closed);
  // A method HTTP does not define: the library cannot read the request (its headers stay unread).
  a = send_raw(idle.port, "FOO /api/state HTTP/1.1\r\nHost: test\r\nConnection: close\r\n\r\n");
  expect_json_error(a, 501);
  EXPECT_NE(a.body().value("error", "").find("FOO"), std::string::npos) << a.text;
  EXPECT_EQ(a.header("Connection"), "close");
  EXPECT_TRUE(a.closed) << "closed after the answer, not at the keep-alive timeout";
  a = send_raw(idle.port, "GET /api/state HTTP/9\r\nHost: test\r\n\r\n");
  expect_json_error(a, 400);
  EXPECT_TRUE(a.closed);
}

TEST(Ranges, EveryErrorAnswerIsItsWholeJsonBodyWhateverRangeIsAsked) {
  IdleServer idle;
  auto c = idle.client();
  for (const char* range : {"bytes=5-10", "bytes=500-", "bytes=0-1,5-2", "bytes=5-2", "bytes=abc", "bytes=-3"}) {
    for (const char* path : {"/api/nothing", "/api/recording.mp4", "/api/command"}) {
      auto r = c.Get(path, {{"Range", range}});
      ASSERT_TRUE(r) << path << " " << range;
      EXPECT_GE(r->status, 400) << path << " " << range;
      EXPECT_FALSE(r->has_header("Content-Range")) << path << " " << range;
      json j = json::parse(r->body, nullptr, false);
      EXPECT_TRUE(j.is_object() && j.value("status", 0) == r->status) << path << " " << range << ": " << r->body;
    }
  }
  auto r = c.Get("/api", {{"Range", "bytes=0-3"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_TRUE(json::parse(r->body, nullptr, false).contains("routes")) << "not cut to 4 bytes: " << r->body;
}

// A download's answer for `range`, its body read from the content provider.
struct Download {
  httplib::Response res;
  std::string body;
};

Download download(const std::filesystem::path& file, const std::string& range) {
  httplib::Request req;
  if (!range.empty()) req.set_header("Range", range);
  Download d;
  EXPECT_TRUE(send_attachment(req, d.res, file, "clip.mp4", "video/mp4"));
  if (d.res.content_provider_) {
    httplib::DataSink sink;
    sink.write = [&](const char* data, size_t n) {
      d.body.append(data, n);
      return true;
    };
    while (d.body.size() < d.res.content_length_)
      if (!d.res.content_provider_(d.body.size(), d.res.content_length_ - d.body.size(), sink)) break;
  }
  return d;
}

TEST(Downloads, OneRangeIs206CutToTheFileAndOnePastTheEndIs416WithAJsonBody) {
  const auto file = std::filesystem::temp_directory_path() / ("set-download-test-" + std::to_string(getpid()));
  std::string data(1000, '\0');
  for (size_t k = 0; k < data.size(); ++k) data[k] = static_cast<char>('a' + k % 26);
  std::ofstream(file, std::ios::binary) << data;

  Download whole = download(file, "");
  EXPECT_EQ(whole.res.status, -1) << "the library's 200";
  EXPECT_EQ(whole.body, data);
  EXPECT_EQ(whole.res.get_header_value("Accept-Ranges"), "bytes");

  Download part = download(file, "bytes=900-2000");
  EXPECT_EQ(part.res.status, 206);
  EXPECT_EQ(part.res.get_header_value("Content-Range"), "bytes 900-999/1000");
  EXPECT_EQ(part.body, data.substr(900));

  Download tail = download(file, "bytes=-10");
  EXPECT_EQ(tail.res.status, 206);
  EXPECT_EQ(tail.res.get_header_value("Content-Range"), "bytes 990-999/1000");
  EXPECT_EQ(tail.body, data.substr(990));

  Download middle = download(file, "bytes=10-19");
  EXPECT_EQ(middle.body, data.substr(10, 10));

  EXPECT_EQ(download(file, "bytes=0-1,5-9").body, data) << "several ranges: the whole file";

  for (const char* past : {"bytes=1000-", "bytes=5000-6000", "bytes=-0"}) {
    Download d = download(file, past);
    EXPECT_EQ(d.res.status, 416) << past;
    EXPECT_EQ(d.res.get_header_value("Content-Range"), "bytes */1000") << past;
    EXPECT_EQ(d.res.get_header_value("Content-Type"), "application/json") << past;
    json j = json::parse(d.res.body, nullptr, false);
    EXPECT_EQ(j.value("status", 0), 416) << d.res.body;
    EXPECT_NE(j.value("error", "").find("range not satisfiable"), std::string::npos) << d.res.body;
  }
  std::filesystem::remove(file);
}

TEST(ServerBind, AHostThatIsNotAnAddressIsRefusedSayingSo) {
  EngineConfig engine = load_engine_config(project_root());
  session::Session session(engine, policy_config_for(engine), {"truth"}, session::SessionOptions{});
  ServerOptions so;
  so.host = "999.1.1.1";
  so.port = 0;
  Server server(session, nullptr, so);
  try {
    server.bind();
    FAIL() << "999.1.1.1 was bound";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot bind 999.1.1.1"), std::string::npos) << what;
    EXPECT_NE(what.find("not an IP address"), std::string::npos) << what;
    EXPECT_EQ(what.find("Success"), std::string::npos) << what;
  }
}

TEST(EstimatorRoute, ABareKindDrivesWithItsAllVariantAndTheAnswerNamesIt) {
  auto factory = [](const std::string& name, const Episode&) { return make_estimator(name, project_root()).estimator; };
  IdleServer idle({"truth", "set:all", "set-tf:all", "mlp:all"}, factory);
  auto c = idle.client();
  for (const auto& [given, drives] : std::vector<std::pair<std::string, std::string>>{
           {"set", "set:all"}, {"set-tf", "set-tf:all"}, {"mlp", "mlp:all"}, {"mlp:all", "mlp:all"}, {"truth", "truth"}}) {
    auto r = c.Post("/api/estimator", json{{"name", given}}.dump(), "application/json");
    ASSERT_TRUE(r) << given;
    EXPECT_EQ(r->status, 200) << given << ": " << r->body;
    EXPECT_EQ(json::parse(r->body, nullptr, false).value("driver", ""), drives) << given << ": " << r->body;
  }
  auto r = c.Post("/api/estimator", R"({"name": "set:walk"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409) << "known, not loaded: " << r->body;
}

}  // namespace
}  // namespace set::web
