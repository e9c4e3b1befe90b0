// Project folders: paths, loading and atomic saving of project.json.
#include "project/Project.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "core/AtomicFile.hpp"
#include "core/TextFile.hpp"

namespace traverse::project {
namespace {

namespace fs = std::filesystem;

fs::path normalised(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec);
  if (ec) p = fs::path(path);
  return p.lexically_normal();
}

std::string withoutTrailingSlash(fs::path p) {
  std::string s = p.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

}  // namespace

bool Camera::operator==(const Camera& o) const {
  return position == o.position && focalPoint == o.focalPoint && viewUp == o.viewUp &&
         viewAngle == o.viewAngle && parallel == o.parallel && parallelScale == o.parallelScale;
}

bool ViewState::operator==(const ViewState& o) const {
  return colourMode == o.colourMode && pointSize == o.pointSize &&
         eyeDomeLighting == o.eyeDomeLighting && clipAbove == o.clipAbove && camera == o.camera;
}

std::string projectFile(const std::string& folder) {
  return (fs::path(folder) / kProjectFileName).string();
}

std::string projectFolder(const std::string& path) {
  const fs::path p = normalised(path);
  std::error_code ec;
  if (p.filename() == kProjectFileName && !fs::is_directory(p, ec)) {
    return withoutTrailingSlash(p.parent_path());
  }
  return withoutTrailingSlash(p);
}

bool isProject(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) return fs::is_regular_file(p / kProjectFileName, ec);
  return p.filename() == kProjectFileName && fs::is_regular_file(p, ec);
}

std::string relativeToFolder(const std::string& path, const std::string& folder) {
  const fs::path p = normalised(path);
  const fs::path rel = p.lexically_relative(normalised(folder));
  if (rel.empty() || *rel.begin() == "..") return withoutTrailingSlash(p);
  return rel == "." ? std::string(".") : withoutTrailingSlash(rel);
}

std::string resolveInFolder(const std::string& path, const std::string& folder) {
  if (path.empty()) return path;
  const fs::path p(path);
  if (p.is_absolute()) return withoutTrailingSlash(p.lexically_normal());
  return withoutTrailingSlash((normalised(folder) / p).lexically_normal());
}

Result<Project> loadProject(const std::string& path) {
  const std::string folder = projectFolder(path);
  const std::string file = projectFile(folder);
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    return Error::io(folder + ": is not a Traverse project (it holds no project.json)");
  }
  auto text = readTextFile(file);
  if (!text) return text.error();
  auto project = projectFromJson(*text, folder, file);
  if (project && project->name.empty()) project->name = fs::path(folder).filename().string();
  return project;
}

Status saveProject(const std::string& folder, const Project& project) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) {
    return Error::io(folder + ": the project folder cannot be created (" + ec.message() + ")");
  }
  return writeFileAtomically(projectFile(folder), toJson(project, folder));
}

Result<ProcessingRun> slamRunFromFolder(const std::string& resultFolder) {
  ProcessingRun run;
  run.resultFolder = withoutTrailingSlash(normalised(resultFolder));
  run.name = fs::path(run.resultFolder).filename().string();
  run.parametersJson = "{}";
  run.reportJson = "{}";
  const std::string reportPath = (fs::path(run.resultFolder) / "report.json").string();
  std::error_code ec;
  if (!fs::exists(reportPath, ec)) return run;
  auto text = readTextFile(reportPath);
  if (!text) return text.error();
  nlohmann::json report = nlohmann::json::parse(*text, nullptr, false);
  if (report.is_discarded() || !report.is_object()) {
    return Error::format(reportPath + ": is not a JSON object");
  }
  if (auto p = report.find("parameters"); p != report.end()) {
    run.parametersJson = p->dump();
    report.erase(p);
  }
  if (auto n = report.find("processName"); n != report.end() && n->is_string() &&
                                            !n->get<std::string>().empty()) {
    run.name = n->get<std::string>();
  }
  run.reportJson = report.dump();
  return run;
}

}  // namespace traverse::project
