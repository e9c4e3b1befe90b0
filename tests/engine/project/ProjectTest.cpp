// project.json: a full round trip, paths relative inside the folder and absolute outside, a
// moved folder, atomic saving, and the one-sentence errors of missing, corrupt and newer files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "TestData.hpp"
#include "project/Project.hpp"
#include "slam/SlamConfig.hpp"

namespace traverse::project {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A project with every kind of entry; `folder` holds its derived files.
Project sampleProject(const fs::path& folder, const fs::path& outside) {
  Project p;
  p.name = "Lab survey";
  p.recordings.push_back({(folder / "recordings/walk.bag").string(), "bag"});
  p.recordings.push_back({(outside / "gt_cloud.ply").string(), "cloud"});
  slam::SlamConfig config;
  config.processName = "walk 1";
  config.intervals = {{2.0, 10.0}, {12.0, 20.0}};
  config.lossDetection = true;
  p.runs.push_back({"slam", "walk 1", (folder / "runs/walk1").string(), slam::toJson(config),
                    R"({"cloudPoints": 123456, "lostTrack": false})"});
  auto d = measure::makeMeasurement("Lab width", measure::MeasurementKind::Distance,
                                    {{3.0, 0.0, 1.5}, {3.0, 5.5, 1.5}});
  auto h = measure::makeMeasurement("Sill", measure::MeasurementKind::HeightDifference,
                                    {{1.0, 0.0, 0.0}, {1.0, 0.0, 0.9}});
  p.measurements.add(*d);
  p.measurements.add(*h);
  p.exports.push_back({(folder / "exports/section.dxf").string(), "section-dxf"});
  p.view.colourMode = "intensity";
  p.view.pointSize = 3.0;
  p.view.eyeDomeLighting = true;
  p.view.clipAbove = 2.0;
  Camera c;
  c.position = {10.5, -20.25, 30.0};
  c.focalPoint = {6.5, 2.75, 1.15};
  c.viewUp = {0.0, 0.0, 1.0};
  c.viewAngle = 30.0;
  c.parallel = true;
  c.parallelScale = 7.25;
  p.view.camera = c;
  return p;
}

void expectSame(const Project& a, const Project& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.recordings.size(), b.recordings.size());
  for (std::size_t i = 0; i < a.recordings.size(); ++i) {
    EXPECT_EQ(a.recordings[i].path, b.recordings[i].path);
    EXPECT_EQ(a.recordings[i].kind, b.recordings[i].kind);
  }
  ASSERT_EQ(a.runs.size(), b.runs.size());
  EXPECT_EQ(a.runs[0].resultFolder, b.runs[0].resultFolder);
  EXPECT_EQ(a.runs[0].name, b.runs[0].name);
  ASSERT_EQ(a.measurements.size(), b.measurements.size());
  for (std::size_t i = 0; i < a.measurements.size(); ++i) {
    EXPECT_EQ(a.measurements.at(i), b.measurements.at(i));
  }
  ASSERT_EQ(a.exports.size(), b.exports.size());
  EXPECT_EQ(a.exports[0].path, b.exports[0].path);
  EXPECT_EQ(a.exports[0].kind, b.exports[0].kind);
  EXPECT_TRUE(a.view == b.view);
}

TEST(Project, RoundTripKeepsEverything) {
  const fs::path dir = test::scratchDir();
  const fs::path folder = dir / "lab.traverse";
  const Project p = sampleProject(folder, dir / "elsewhere");
  ASSERT_TRUE(saveProject(folder.string(), p).ok());
  EXPECT_TRUE(isProject(folder.string()));
  EXPECT_TRUE(isProject((folder / "project.json").string()));
  EXPECT_FALSE(fs::exists(folder / "project.json.tmp"));
  auto loaded = loadProject(folder.string());
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  expectSame(p, *loaded);
  // The run's full parameters survive: they parse back into the same configuration.
  auto config = slam::slamConfigFromJson(loaded->runs[0].parametersJson);
  ASSERT_TRUE(config.ok()) << config.error().message;
  EXPECT_EQ(config->processName, "walk 1");
  ASSERT_EQ(config->intervals.size(), 2u);
  EXPECT_DOUBLE_EQ(config->intervals[1].from, 12.0);
  EXPECT_TRUE(config->lossDetection);
  EXPECT_NE(loaded->runs[0].reportJson.find("123456"), std::string::npos);
  // Naming project.json reads the same project.
  auto byFile = loadProject((folder / "project.json").string());
  ASSERT_TRUE(byFile.ok());
  expectSame(p, *byFile);
}

TEST(Project, PathsInsideAreRelativeAndFollowAMovedFolder) {
  const fs::path dir = test::scratchDir();
  const fs::path folder = dir / "a";
  const Project p = sampleProject(folder, dir / "elsewhere");
  ASSERT_TRUE(saveProject(folder.string(), p).ok());
  const std::string text = readText(folder / "project.json");
  EXPECT_NE(text.find("\"recordings/walk.bag\""), std::string::npos);
  EXPECT_NE(text.find("\"runs/walk1\""), std::string::npos);
  EXPECT_NE(text.find("\"exports/section.dxf\""), std::string::npos);
  EXPECT_NE(text.find("\"" + (dir / "elsewhere/gt_cloud.ply").string() + "\""),
            std::string::npos);
  fs::rename(folder, dir / "b");
  auto moved = loadProject((dir / "b").string());
  ASSERT_TRUE(moved.ok()) << moved.error().message;
  EXPECT_EQ(moved->recordings[0].path, (dir / "b/recordings/walk.bag").string());
  EXPECT_EQ(moved->recordings[1].path, (dir / "elsewhere/gt_cloud.ply").string());
  EXPECT_EQ(moved->runs[0].resultFolder, (dir / "b/runs/walk1").string());
  EXPECT_EQ(relativeToFolder((dir / "b/x/../y.ply").string(), (dir / "b").string()), "y.ply");
  EXPECT_EQ(relativeToFolder((dir / "bb/y.ply").string(), (dir / "b").string()),
            (dir / "bb/y.ply").string());
}

TEST(Project, FailedSaveKeepsThePreviousFile) {
  const fs::path folder = fs::path(test::scratchDir()) / "p";
  Project p = sampleProject(folder, folder);
  ASSERT_TRUE(saveProject(folder.string(), p).ok());
  const std::string before = readText(folder / "project.json");
  fs::create_directories(folder / "project.json.tmp");  // the temporary cannot be written
  p.name = "changed";
  const Status failed = saveProject(folder.string(), p);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().message.find("project.json"), std::string::npos);
  EXPECT_EQ(readText(folder / "project.json"), before);
  fs::remove(folder / "project.json.tmp");
  EXPECT_EQ(loadProject(folder.string())->name, "Lab survey");
}

TEST(Project, MissingCorruptAndNewerFilesAreOneSentence) {
  const fs::path dir = test::scratchDir();
  auto missing = loadProject((dir / "nothing").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, ErrorKind::Io);
  EXPECT_NE(missing.error().message.find("nothing"), std::string::npos);
  EXPECT_NE(missing.error().message.find("no project.json"), std::string::npos);

  writeText(dir / "corrupt/project.json", R"({"format": "traverse-project", "version": 1, "na)");
  auto corrupt = loadProject((dir / "corrupt").string());
  ASSERT_FALSE(corrupt.ok());
  EXPECT_EQ(corrupt.error().kind, ErrorKind::Format);
  EXPECT_NE(corrupt.error().message.find("corrupt/project.json"), std::string::npos);
  EXPECT_NE(corrupt.error().message.find("not valid JSON"), std::string::npos);
  EXPECT_EQ(corrupt.error().message.find('\n'), std::string::npos);

  writeText(dir / "newer/project.json", R"({"format": "traverse-project", "version": 7})");
  auto newer = loadProject((dir / "newer").string());
  ASSERT_FALSE(newer.ok());
  EXPECT_EQ(newer.error().kind, ErrorKind::Unsupported);
  EXPECT_NE(newer.error().message.find("newer Traverse"), std::string::npos);
  EXPECT_NE(newer.error().message.find("7"), std::string::npos);

  writeText(dir / "other/project.json", R"({"name": "an npm project?"})");
  auto other = loadProject((dir / "other").string());
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.error().message.find("not a Traverse project"), std::string::npos);

  writeText(dir / "typed/project.json",
            R"({"format": "traverse-project", "version": 1, "recordings": [{"path": 3}]})");
  auto typed = loadProject((dir / "typed").string());
  ASSERT_FALSE(typed.ok());
  EXPECT_EQ(typed.error().kind, ErrorKind::Format);
  EXPECT_NE(typed.error().message.find("recording 1 'path' is not text"), std::string::npos)
      << typed.error().message;

  writeText(dir / "camera/project.json",
            R"({"format": "traverse-project", "version": 1,
                "view": {"camera": {"position": [1, 2], "focalPoint": [0, 0, 0],
                                    "viewUp": [0, 0, 1]}}})");
  auto camera = loadProject((dir / "camera").string());
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.error().message.find("view.camera 'position' is not [x, y, z]"),
            std::string::npos)
      << camera.error().message;

  writeText(dir / "measure/project.json",
            R"({"format": "traverse-project", "version": 1,
                "measurements": {"version": 1, "measurements": [{"name": "x"}]}})");
  auto measures = loadProject((dir / "measure").string());
  ASSERT_FALSE(measures.ok());
  EXPECT_NE(measures.error().message.find("measurement 1"), std::string::npos);
}

TEST(Project, AnOlderMinimalFileReadsWithDefaults) {
  const fs::path dir = test::scratchDir();
  writeText(dir / "min/project.json", R"({"format": "traverse-project", "version": 1})");
  auto p = loadProject((dir / "min").string());
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_TRUE(p->recordings.empty());
  EXPECT_EQ(p->measurements.size(), 0u);
  EXPECT_EQ(p->view.colourMode, "height");
  EXPECT_FALSE(p->view.camera.has_value());
  EXPECT_EQ(p->name, "min");  // no name: the folder's
}

TEST(Project, SlamRunFromAResultFolderSplitsParametersAndReport) {
  const fs::path dir = test::scratchDir();
  slam::SlamConfig config;
  config.processName = "corridor";
  config.skipFirstInterval = true;
  config.fixedInterval = 15.0;
  writeText(dir / "result/report.json",
            "{\"processName\": \"corridor\", \"cloudPoints\": 4242, \"parameters\": " +
                slam::toJson(config) + "}");
  auto run = slamRunFromFolder((dir / "result").string());
  ASSERT_TRUE(run.ok()) << run.error().message;
  EXPECT_EQ(run->name, "corridor");
  EXPECT_EQ(run->resultFolder, (dir / "result").string());
  auto back = slam::slamConfigFromJson(run->parametersJson);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->skipFirstInterval);
  EXPECT_DOUBLE_EQ(back->fixedInterval, 15.0);
  EXPECT_NE(run->reportJson.find("4242"), std::string::npos);
  EXPECT_EQ(run->reportJson.find("parameters"), std::string::npos);

  fs::create_directories(dir / "bare");
  auto bare = slamRunFromFolder((dir / "bare").string());
  ASSERT_TRUE(bare.ok());
  EXPECT_EQ(bare->name, "bare");
  EXPECT_EQ(bare->parametersJson, "{}");

  writeText(dir / "broken/report.json", "{\"processName\": ");
  auto broken = slamRunFromFolder((dir / "broken").string());
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().message.find("broken/report.json"), std::string::npos);
}

}  // namespace
}  // namespace traverse::project
