#pragma once
// A Traverse project (DESIGN §3): a folder holding project.json and the files derived in it.
//
// project.json lists the recordings and clouds opened (bags, PLY/PCD/LAS...), the processing
// runs with their full parameters and reports, the measurements (engine/measure's list), the
// files exported, and the view (colour mode, point size, eye-dome lighting, camera).
//
// Paths: in memory every path is absolute. On disk a path inside the project folder is
// written relative to it ("runs/slam1"), any other path absolute; relative paths are resolved
// against the folder when read, so a project folder can be moved or copied as a whole.
// Saving is atomic (project.json.tmp renamed onto project.json): a failed save leaves the
// previous project.json as it was. Camera positions are world metres (no scene origin).
// Pure functions of their arguments and the file system; thread-safe.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/Result.hpp"
#include "measure/Measurements.hpp"

namespace traverse::project {

// The version of project.json this build writes; it reads this one and older ones.
constexpr int kFormatVersion = 1;
constexpr const char* kProjectFileName = "project.json";

struct Recording {
  std::string path;  // absolute
  std::string kind;  // "bag" or "cloud"
};

// One processing run (today: a SLAM Post-process) and where its outputs are.
struct ProcessingRun {
  std::string kind = "slam";
  std::string name;            // the process name the user gave
  std::string resultFolder;    // absolute
  std::string parametersJson;  // JSON object text: every parameter the run used
  std::string reportJson;      // JSON object text: the run's report ("{}" if none)
};

struct ExportRecord {
  std::string path;  // absolute
  std::string kind;  // "section-dxf", "section-svg", "section-ply", "measurements-csv", ...
};

struct Camera {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // [m] world
  Eigen::Vector3d focalPoint = Eigen::Vector3d::Zero();  // [m] world
  Eigen::Vector3d viewUp = Eigen::Vector3d::UnitZ();
  double viewAngle = 30.0;  // [deg] perspective
  bool parallel = false;
  double parallelScale = 1.0;  // [m] half height of a parallel view

  bool operator==(const Camera& o) const;
};

struct ViewState {
  std::string colourMode = "height";  // height intensity ring pose plane label
  double pointSize = 0.0;             // [px]; 0: automatic
  bool eyeDomeLighting = false;
  std::optional<double> clipAbove;    // [m] world z above which points are hidden
  std::optional<Camera> camera;

  bool operator==(const ViewState& o) const;
};

struct Project {
  std::string name;  // shown in the window title; loadProject gives the folder's name if empty
  std::vector<Recording> recordings;
  std::vector<ProcessingRun> runs;
  measure::MeasurementList measurements;
  std::vector<ExportRecord> exports;
  ViewState view;
};

// FOLDER/project.json.
std::string projectFile(const std::string& folder);
// The project folder of `path`: its parent if it names a file project.json, else `path`.
std::string projectFolder(const std::string& path);
// Whether `path` is a folder holding project.json or a file named project.json.
bool isProject(const std::string& path);

// Reads FOLDER/project.json (or `path` naming a project.json). Errors are one sentence
// naming the file: no project.json there (Io), not JSON or a field of the wrong type
// (Format, with the place), written by a newer Traverse (Unsupported).
Result<Project> loadProject(const std::string& path);
// Writes FOLDER/project.json atomically, creating FOLDER if needed.
Status saveProject(const std::string& folder, const Project& project);

// The text of project.json for a project in `folder` (paths relative to it where inside).
std::string toJson(const Project& project, const std::string& folder);
// Parses project.json text; `folder` resolves relative paths; `source` names the file in
// errors.
Result<Project> projectFromJson(const std::string& text, const std::string& folder,
                                const std::string& source);

// A run from a SLAM result folder: its report.json's "parameters" become the run's
// parameters, the rest its report. A folder without report.json gives a run with empty
// objects; an unreadable report.json is a Format error naming it.
Result<ProcessingRun> slamRunFromFolder(const std::string& resultFolder);

// `path` written for `folder`: relative when inside it, else absolute (both normalised).
std::string relativeToFolder(const std::string& path, const std::string& folder);
// `path` read from `folder`'s project.json: relative paths are resolved against `folder`.
std::string resolveInFolder(const std::string& path, const std::string& folder);

}  // namespace traverse::project
