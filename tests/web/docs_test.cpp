// The docs against the code: docs/http-api.md lists exactly the server's routes, README.md stays
// short, and every repository path the README and docs/ name exists (no link leaves the repository).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "common/paths.h"
#include "web/server_context.h"

namespace set::web {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<fs::path> doc_files() {
  std::vector<fs::path> files = {project_root() / "README.md"};
  for (const auto& entry : fs::directory_iterator(project_root() / "docs"))
    if (entry.path().extension() == ".md") files.push_back(entry.path());
  return files;
}

TEST(Docs, HttpApiPageListsEveryRouteAndNoOther) {
  std::set<std::string> in_code = {"GET /events", "GET /video.mjpg", "GET /", "GET /<file>"};  // streams, static files
  for (const Route& r : routes()) in_code.insert(std::string(r.method) + " " + (r.shown ? r.shown : r.path));
  std::set<std::string> in_docs;
  const std::regex row(R"(^\| (GET|POST) \| `([^`]+)` \|)");
  std::istringstream page(read_text(project_root() / "docs" / "http-api.md"));
  for (std::string line; std::getline(page, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) in_docs.insert(m[1].str() + " " + m[2].str());
  }
  for (const auto& r : in_code) EXPECT_TRUE(in_docs.count(r)) << r << " is served but not in docs/http-api.md";
  for (const auto& r : in_docs) EXPECT_TRUE(in_code.count(r)) << r << " is in docs/http-api.md but not served";
}

TEST(Docs, NoLinkLeavesTheRepository) {
  const std::regex link(R"(\]\(([^)]*)\))");
  int links = 0;
  for (const auto& file : doc_files()) {
    const std::string text = read_text(file);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it, ++links)
      EXPECT_EQ((*it)[1].str().find("://"), std::string::npos) << file << " links outside: " << (*it)[1];
  }
  EXPECT_GT(links, 10) << "the docs link to each other";
}

TEST(Docs, ReadmeIsAtMost15KB) { EXPECT_LE(fs::file_size(project_root() / "README.md"), 15000u); }

TEST(Docs, EveryRepositoryPathTheDocsNameExists) {
  // `app/serve.cpp`, `configs/scenarios/`, links like (docs/policy.md#anchor) or (policy.md).
  const std::regex quoted(R"(`((?:app|common|configs|docs|engine|estimator|scripts|tests|web|assets)/[^`*<> ]*)`)");
  const std::regex link(R"(\]\(([^)#:]+)(#[^)]*)?\))");
  int checked = 0;
  for (const auto& file : doc_files()) {
    const std::string text = read_text(file);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), quoted); it != std::sregex_iterator(); ++it) {
      std::string path = (*it)[1];
      if (path.find("docs/results/") == 0) continue;  // written by the tools, not committed by hand
      if (std::regex_search(path, std::regex("(^|/)[A-Z_]{3,}(\\.|/|$)"))) continue;  // a placeholder: configs/skills/NAME.json
      const fs::path at = project_root() / path;  // a file, a folder, or a module named without .h
      EXPECT_TRUE(fs::exists(at) || fs::exists(at.string() + ".h")) << file.filename() << " names " << path;
      ++checked;
    }
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it) {
      const std::string target = (*it)[1];
      EXPECT_EQ(target.find(".."), std::string::npos) << file.filename() << " links out of the repository: " << target;
      EXPECT_TRUE(fs::exists(file.parent_path() / target)) << file.filename() << " links to a missing " << target;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

}  // namespace
}  // namespace set::web
