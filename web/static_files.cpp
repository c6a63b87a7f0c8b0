// The dashboard's files: web/static/ only, plus exactly two uPlot files from node_modules.
// Paths are checked segment by segment (no "..", no hidden files) and then against the folder.
#include <fstream>
#include <sstream>

#include "web/server_context.h"

namespace set::web {

namespace {

const char* content_type(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".ico") return "image/x-icon";
  return nullptr;  // anything else is not served
}

bool safe_relative(const std::string& path) {
  if (path.empty() || path.size() > 200 || path.front() == '/') return false;
  for (char c : path)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '/' || c == '.' || c == '-' || c == '_')) return false;
  std::istringstream segments(path);
  std::string s;
  while (std::getline(segments, s, '/'))
    if (s.empty() || s.front() == '.') return false;  // "..", ".git", "//"
  return true;
}

bool send_file(const std::filesystem::path& dir, const std::string& relative, httplib::Response& res) {
  std::error_code ec;
  auto root = std::filesystem::canonical(dir, ec);
  if (ec) return false;
  auto file = std::filesystem::weakly_canonical(root / relative, ec);
  if (ec || !std::filesystem::is_regular_file(file)) return false;
  auto rel = file.lexically_relative(root).string();
  if (rel.empty() || rel.rfind("..", 0) == 0) return false;  // a symlink out of the folder
  const char* type = content_type(file);
  if (!type) return false;
  std::ifstream in(file, std::ios::binary);
  std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  res.set_header("Cache-Control", "no-cache");
  res.set_content(std::move(body), type);
  return true;
}

}  // namespace

void serve_static(ServerContext& ctx, const httplib::Request& req, httplib::Response& res) {
  std::string path = req.matches.size() > 1 ? req.matches[1].str() : "";
  if (path.empty()) path = "index.html";
  if (path.find("..") != std::string::npos || !safe_relative(path))
    return json_error(res, 400, "bad path: " + req.path, "path");
  static const std::string kVendor = "vendor/uplot/";
  if (path.rfind(kVendor, 0) == 0) {
    std::string name = path.substr(kVendor.size());
    if ((name == "uPlot.iife.min.js" || name == "uPlot.min.css") && send_file(ctx.options.uplot_dir, name, res)) return;
    return json_error(res, 404, "uPlot is not installed (npm ci): " + req.path);
  }
  if (path.rfind("api/", 0) == 0 || !send_file(ctx.options.static_dir, path, res))
    json_error(res, 404, "no such resource: " + req.path);
}

}  // namespace set::web
