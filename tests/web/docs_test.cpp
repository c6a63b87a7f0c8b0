// The docs against the code: docs/http-api.md lists exactly the server's routes, README.md stays
// short, every repository path the README and docs/ name exists (no link leaves the repository),
// and no source, config, script or doc cites a document outside the repository or an issue number.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/paths.h"
#include "tests/common/temp_dir.h"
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

// The text outside fenced code blocks: code there (a C++ lambda's `[](...)`) is not a link.
std::string prose_of(const std::string& markdown) {
  std::istringstream in(markdown);
  std::string prose;
  bool in_code = false;
  for (std::string line; std::getline(in, line);) {
    const size_t start = line.find_first_not_of(' ');
    if (start != std::string::npos && line.compare(start, 3, "```") == 0) in_code = !in_code;
    else if (!in_code) prose += line;
    prose += '\n';
  }
  return prose;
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
  const std::regex quoted(R"(`((?:app|common|configs|docs|engine|estimator|rl|scripts|tests|web|assets)/[^`*<> ]*)`)");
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
    const std::string prose = prose_of(text);
    for (auto it = std::sregex_iterator(prose.begin(), prose.end(), link); it != std::sregex_iterator(); ++it) {
      const std::string target = (*it)[1];
      EXPECT_EQ(target.find(".."), std::string::npos) << file.filename() << " links out of the repository: " << target;
      EXPECT_TRUE(fs::exists(file.parent_path() / target)) << file.filename() << " links to a missing " << target;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

// "FILE:LINE: text" for each line of the source, config, script and docs files under root that
// cites a document outside the repository or an issue, by number or by name (what a reader of the
// repository cannot open). Skips the build folders, node_modules/, hidden folders but .ci/, and the
// git-ignored outputs (datasets/, runs/, out/).
std::vector<std::string> outside_citations(const fs::path& root) {
  // Built from pieces, so that this file does not cite what it looks for.
  const std::string design = std::string("DESIGN") + "\\.md", notes = std::string("research") + "/";
  const std::regex cite(design + "|" + notes + R"(|issue [0-9]|\(#[0-9]+\)|[Ii]ssue #?[0-9]|[Ii]ssue ")");
  const std::set<std::string> extensions = {".cpp", ".h",  ".json", ".md",  ".sh",  ".py",
                                            ".js",  ".mjs", ".html", ".css", ".txt", ".xml"};
  const std::set<std::string> skipped = {"datasets", "runs", "out"};
  std::vector<std::string> found;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory()) {
      const bool hidden = name[0] == '.' && name != ".ci";
      if (hidden || name == "node_modules" || (it.depth() == 0 && (skipped.count(name) || name.rfind("build", 0) == 0)))
        it.disable_recursion_pending();
      continue;
    }
    const bool in_ci = it->path().parent_path().filename() == ".ci";
    if (!it->is_regular_file() || (!extensions.count(it->path().extension().string()) && !in_ci)) continue;
    std::ifstream in(it->path());
    std::string line;
    for (int number = 1; std::getline(in, line); ++number)
      if (std::regex_search(line, cite))
        found.push_back(fs::relative(it->path(), root).generic_string() + ":" + std::to_string(number) + ": " + line);
  }
  std::sort(found.begin(), found.end());
  return found;
}

TEST(Docs, NoFileCitesADocumentOutsideTheRepository) {
  for (const auto& hit : outside_citations(project_root()))
    ADD_FAILURE() << hit << "\n  (say the fact, or point to the docs/ page that says it)";
}

TEST(Docs, TheCitationCheckFindsEachKindOfCitation) {
  const test::TempDir tmp;
  const fs::path root = tmp.path;
  const auto write = [&](const std::string& file, const std::string& text) {
    fs::create_directories((root / file).parent_path());
    std::ofstream(root / file) << text;
  };
  write("engine/a.h", std::string("// fine\n// the rule of ") + "DESIGN" + ".md\n");
  write("configs/b.json", std::string("{\"_comment\": \"see ") + "research" + "/robot.md\"}\n");
  write("docs/c.md", std::string("asked for in is") + "sue 5\n\nfixed (#" + "12)\n");
  write("scripts/d.sh", std::string("# Is") + "sue #7\n# the is" + "sue \"Evaluation\"\n");
  write(".ci/run", std::string("# is") + "sue 3\n");
  write("docs/fine.md", "an issue with the data, issue #a, (#x), design.md\n");
  write("build/e.h", std::string("// ") + "DESIGN" + ".md\n");       // build output: not looked at
  write("node_modules/f.js", std::string("// is") + "sue 9\n");      // dependencies: not looked at
  write(".git/g.txt", std::string("is") + "sue 9\n");                // hidden: not looked at
  write("engine/h.bin", std::string("is") + "sue 9\n");              // not a source, config or doc
  const std::vector<std::string> expected = {
      ".ci/run:1: # is" + std::string("sue 3"),
      "configs/b.json:1: {\"_comment\": \"see " + std::string("research") + "/robot.md\"}",
      "docs/c.md:1: asked for in is" + std::string("sue 5"),
      "docs/c.md:3: fixed (#" + std::string("12)"),
      "engine/a.h:2: // the rule of " + std::string("DESIGN") + ".md",
      "scripts/d.sh:1: # Is" + std::string("sue #7"),
      "scripts/d.sh:2: # the is" + std::string("sue \"Evaluation\"")};
  EXPECT_EQ(outside_citations(root), expected);
}

}  // namespace
}  // namespace set::web
