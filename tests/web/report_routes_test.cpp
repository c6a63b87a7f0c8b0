// The evaluation report over HTTP (serve --reports DIR): GET /api/report answers the newest
// report.md with its PNG figures, GET /api/report/<name>.png serves only the PNGs of that folder,
// and a missing folder, a missing report or a path that reaches elsewhere answers a JSON error.
#include "tests/live/video_support.h"
#include "tests/web/live_server.h"

namespace set::web {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::Live;
using video::test::TempDir;

// What eval --suite paper writes, in small: a heading, a paragraph, a pipe table and a figure.
const std::string kReport =
    "# Evaluation report\n\nN = 4 trials per cell.\n\n| estimator | h |\n| --- | --- |\n| set | 0.0123 |\n\n"
    "## Figures\n\n![fig4-cross-transfer.png](fig4-cross-transfer.png)\n";
const std::string kPng = std::string("\x89PNG\r\n\x1a\n", 8) + "not really an image, but the server only serves it";

struct Response {
  int status = 0;
  std::string type, body;
  json json_body() const { return json::parse(body, nullptr, false); }
};

Response get(const Live& live, const std::string& path) {
  auto c = live.client();
  auto r = c.Get(path.c_str());
  if (!r) return {};
  return {r->status, r->get_header_value("Content-Type"), r->body};
}

// A report folder as eval writes it, plus a file that must never be served.
fs::path write_report(const fs::path& dir, const std::string& markdown = kReport) {
  fs::create_directories(dir);
  std::ofstream(dir / "report.md") << markdown;
  std::ofstream(dir / "fig4-cross-transfer.png", std::ios::binary) << kPng;
  std::ofstream(dir / "trace-jump.png", std::ios::binary) << kPng << "2";
  std::ofstream(dir / "results.json") << "{}";
  std::ofstream(dir / "trials.jsonl") << "{}\n";
  return dir;
}

TEST(ReportRoutes, ServeTheReportWithItsFigures) {
  TempDir dir;
  fs::path report = write_report(dir.path / "eval-report");
  Live live(true, 16, [&](ServerOptions& o) { o.reports_dir = report; });
  live.wait_state();
  Response r = get(live, "/api/report");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.type, "application/json");
  json j = r.json_body();
  EXPECT_EQ(j["markdown"], kReport);
  EXPECT_EQ(j["name"], "eval-report");
  EXPECT_EQ(j["file"], "report.md");
  EXPECT_EQ(j["bytes"].get<size_t>(), kReport.size());
  EXPECT_TRUE(j["results_json"].get<bool>());
  EXPECT_FALSE(j["modified"].get<std::string>().empty());
  ASSERT_EQ(j["figures"].size(), 2u);  // PNGs only, by name
  EXPECT_EQ(j["figures"][0]["name"], "fig4-cross-transfer.png");
  EXPECT_EQ(j["figures"][0]["url"], "/api/report/fig4-cross-transfer.png");
  EXPECT_EQ(j["figures"][0]["bytes"].get<size_t>(), kPng.size());
  EXPECT_EQ(j["figures"][1]["name"], "trace-jump.png");

  Response md = get(live, "/api/report?format=markdown");
  ASSERT_EQ(md.status, 200);
  EXPECT_EQ(md.type.rfind("text/markdown", 0), 0u) << md.type;
  EXPECT_EQ(md.body, kReport);
  EXPECT_EQ(get(live, "/api/report?format=pdf").json_body()["field"], "format");

  for (const auto& figure : j["figures"]) {
    Response png = get(live, figure["url"]);
    ASSERT_EQ(png.status, 200) << figure;
    EXPECT_EQ(png.type, "image/png");
    EXPECT_EQ(png.body.substr(0, 8), kPng.substr(0, 8));
  }
  EXPECT_EQ(get(live, "/api/report/fig4-cross-transfer.png").body, kPng);
}

TEST(ReportRoutes, AFolderOfRunsServesTheNewestReport) {
  TempDir dir;
  write_report(dir.path / "runs" / "older", "# older\n");
  fs::path newer = write_report(dir.path / "runs" / "newer", "# newer\n");
  fs::last_write_time(dir.path / "runs" / "older" / "report.md",
                      fs::file_time_type::clock::now() - std::chrono::hours(2));
  fs::remove(newer / "trace-jump.png");
  Live live(true, 16, [&](ServerOptions& o) { o.reports_dir = dir.path / "runs"; });
  live.wait_state();
  json j = get(live, "/api/report").json_body();
  EXPECT_EQ(j["markdown"], "# newer\n");
  EXPECT_EQ(j["name"], "newer");
  EXPECT_EQ(j["figures"].size(), 1u);                              // the newest report's own figures
  EXPECT_EQ(get(live, "/api/report/trace-jump.png").status, 404);  // only in the older run
}

TEST(ReportRoutes, NoFolderGivenAnswers503SayingHowToGiveOne) {
  Live live;
  live.wait_state();
  for (const char* path : {"/api/report", "/api/report/fig4-cross-transfer.png"}) {
    Response r = get(live, path);
    EXPECT_EQ(r.status, 503) << path;
    EXPECT_EQ(r.type, "application/json");
    EXPECT_NE(r.json_body().value("error", "").find("--reports"), std::string::npos) << r.body;
  }
}

TEST(ReportRoutes, AMissingFolderOrReportAnswers404NamingTheFolder) {
  TempDir dir;
  {
    Live live(true, 16, [&](ServerOptions& o) { o.reports_dir = dir.path / "not-there"; });
    live.wait_state();
    Response r = get(live, "/api/report");
    EXPECT_EQ(r.status, 404);
    EXPECT_NE(r.json_body().value("error", "").find("not-there"), std::string::npos) << r.body;
    EXPECT_NE(r.json_body().value("error", "").find("eval --suite paper"), std::string::npos) << r.body;
  }
  fs::create_directories(dir.path / "empty");
  Live live(true, 16, [&](ServerOptions& o) { o.reports_dir = dir.path / "empty"; });
  live.wait_state();
  Response r = get(live, "/api/report");
  EXPECT_EQ(r.status, 404);
  EXPECT_NE(r.json_body().value("error", "").find("no report.md"), std::string::npos) << r.body;
}

TEST(ReportRoutes, OnlyPlainNamesOfThePngsInTheFolderAreServed) {
  TempDir dir;
  fs::path report = write_report(dir.path / "report");
  std::ofstream(dir.path / "outside.png", std::ios::binary) << kPng;  // beside the folder, not in it
  std::ofstream(report / ".hidden.png", std::ios::binary) << kPng;
  fs::create_symlink(dir.path / "outside.png", report / "link.png");
  Live live(true, 16, [&](ServerOptions& o) { o.reports_dir = report; });
  live.wait_state();
  for (const char* path :
       {"/api/report/../outside.png", "/api/report/..%2Foutside.png", "/api/report/%2e%2e%2foutside.png",
        "/api/report/..", "/api/report/.hidden.png", "/api/report/report.md", "/api/report/results.json",
        "/api/report/fig4-cross-transfer.png%00.md", "/api/report/sub%2Ffig.png", "/api/report/"}) {
    Response r = get(live, path);
    EXPECT_GE(r.status, 400) << path;
    EXPECT_LT(r.status, 500) << path;
    EXPECT_EQ(r.type, "application/json") << path;
    EXPECT_NE(r.body, kPng) << path;
  }
  Response link = get(live, "/api/report/link.png");  // a link out of the folder
  EXPECT_EQ(link.status, 404);
  Response nope = get(live, "/api/report/nope.png");
  EXPECT_EQ(nope.status, 404);
  EXPECT_EQ(nope.json_body()["field"], "file");
  json listed = get(live, "/api/report").json_body();
  for (const auto& f : listed["figures"]) EXPECT_NE(f["name"], "link.png");
  EXPECT_EQ(get(live, "/api/state").status, 200);  // the server runs on
  EXPECT_TRUE(live.session->running());
}

}  // namespace
}  // namespace set::web
