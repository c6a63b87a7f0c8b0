// The evaluation report on the dashboard: GET /api/report answers the newest report.md under
// `serve --reports DIR` (DIR/report.md or DIR/<run>/report.md, as `eval --suite paper --out`
// writes it) with the list of its PNG figures; GET /api/report/<name>.png serves one of them.
// Only plain names of PNG files that exist in that report's folder are served: no paths, no
// hidden files, no links out of the folder.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <fstream>
#include <optional>

#include "web/http_error.h"
#include "web/server_context.h"

namespace set::web {

namespace {

namespace fs = std::filesystem;

constexpr uintmax_t kMaxReportBytes = 4 << 20;  // a report.md is tens of kB

struct FoundReport {
  fs::path dir, markdown;
  fs::file_time_type modified;
};

// DIR/report.md and DIR/*/report.md: the newest (by modification time).
std::optional<FoundReport> newest_report(const fs::path& root) {
  std::optional<FoundReport> best;
  auto consider = [&](const fs::path& dir) {
    std::error_code ec;
    const fs::path md = dir / "report.md";
    if (!fs::is_regular_file(md, ec)) return;
    const auto t = fs::last_write_time(md, ec);
    if (ec) return;
    if (!best || t > best->modified) best = FoundReport{dir, md, t};
  };
  consider(root);
  std::error_code ec;
  for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory(ec) && it->path().filename().string().front() != '.') consider(it->path());
  return best;
}

// A figure's name as a client may ask for it: letters, digits, '-', '_', '.', not hidden, ".png".
bool plain_png_name(const std::string& name) {
  if (name.size() < 5 || name.size() > 200 || name.front() == '.' || name.find("..") != std::string::npos) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return name.compare(name.size() - 4, 4, ".png") == 0;
}

// The PNGs directly in dir (regular files, not links), by name.
std::vector<fs::path> figures_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && !it->is_symlink(ec) && plain_png_name(it->path().filename().string()))
      out.push_back(it->path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string utc_text(fs::file_time_type t) {
  const auto system = std::chrono::time_point_cast<std::chrono::system_clock::duration>(
      t - fs::file_time_type::clock::now() + std::chrono::system_clock::now());
  std::time_t seconds = std::chrono::system_clock::to_time_t(system);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// The newest report, or an HttpError saying why there is none (503: no folder given; 404: none there).
FoundReport find_report(const ServerContext& ctx) {
  const fs::path& root = ctx.options.reports_dir;
  if (root.empty())
    throw HttpError(503, "",
                    "no report folder: start serve with --reports DIR, the folder `set-inspector eval --suite paper "
                    "--out DIR` writes");
  std::error_code ec;
  if (!fs::is_directory(root, ec))
    throw HttpError(404, "",
                    "the report folder " + root.string() +
                        " does not exist: run `set-inspector eval --suite paper --out " + root.string() + "`");
  auto found = newest_report(root);
  if (!found)
    throw HttpError(404, "",
                    "no report.md in " + root.string() +
                        " or its subfolders: run `set-inspector eval --suite paper "
                        "--out " +
                        root.string() + "`");
  return *found;
}

// ?format=json (default): {"folder", "name", "file", "modified", "bytes", "markdown", "figures":
// [{"name", "url", "bytes"}], "results_json"}; ?format=markdown: report.md as text/markdown.
void get_report(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
  if (format != "json" && format != "markdown")
    throw HttpError(400, "format", "format: '" + format + "' is not one of json, markdown");
  FoundReport report = find_report(ctx);
  std::error_code ec;
  const uintmax_t bytes = fs::file_size(report.markdown, ec);
  if (ec || bytes > kMaxReportBytes)
    throw HttpError(500, "", "cannot read " + report.markdown.string() + (ec ? ": " + ec.message() : ": too large"));
  std::ifstream in(report.markdown, std::ios::binary);
  std::string markdown((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw HttpError(500, "", "cannot read " + report.markdown.string());
  res.set_header("Cache-Control", "no-cache");
  if (format == "markdown") {
    res.set_content(std::move(markdown), "text/markdown; charset=utf-8");
    return;
  }
  nlohmann::json figures = nlohmann::json::array();
  for (const auto& f : figures_in(report.dir)) {
    const std::string name = f.filename().string();
    figures.push_back({{"name", name}, {"url", "/api/report/" + name}, {"bytes", fs::file_size(f, ec)}});
  }
  nlohmann::json body = {{"folder", report.dir.string()},
                         {"name", report.dir.filename().string()},
                         {"file", "report.md"},
                         {"modified", utc_text(report.modified)},
                         {"bytes", bytes},
                         {"markdown", markdown},
                         {"figures", figures},
                         {"results_json", fs::is_regular_file(report.dir / "results.json", ec)}};
  res.status = 200;
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
}

void get_report_figure(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  const std::string name = req.matches.size() > 1 ? req.matches[1].str() : "";
  if (!plain_png_name(name))
    throw HttpError(400, "file",
                    "file: '" + name + "' is not the plain name of a PNG figure (e.g. fig4-cross-transfer.png)");
  FoundReport report = find_report(ctx);
  for (const auto& f : figures_in(report.dir)) {
    if (f.filename().string() != name) continue;
    std::ifstream in(f, std::ios::binary);
    std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::move(png), "image/png");
    return;
  }
  throw HttpError(404, "file", "no figure " + name + " in " + report.dir.string());
}

}  // namespace

const std::vector<Route>& report_routes() {
  static const std::vector<Route> table = {
      {"GET", "/api/report", get_report,
       "the newest evaluation report (serve --reports DIR): markdown and its figures; ?format=markdown for the text"},
      {"GET", R"(/api/report/([^/]*))", get_report_figure, "one of the report's PNG figures", "/api/report/<name>.png"},
  };
  return table;
}

}  // namespace set::web
