// The measurement list (undo/redo, JSON, CSV) and point snapping on a known scene.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "TestData.hpp"
#include "measure/Measurements.hpp"
#include "measure/PointSnapper.hpp"

namespace traverse::measure {
namespace {

Measurement distance(const std::string& name, Eigen::Vector3d a, Eigen::Vector3d b) {
  auto m = makeMeasurement(name, MeasurementKind::Distance, {a, b});
  if (!m) throw std::runtime_error(m.error().message);
  return *m;
}

MeasurementList sampleList() {
  MeasurementList list;
  list.add(distance("door, width", {0, 0, 1}, {0.9, 0, 1}));
  list.add(*makeMeasurement("skirting", MeasurementKind::Polyline,
                            {{0, 0, 0}, {3, 0, 0}, {3, 4, 0}, {3, 4, 2.5}}));
  list.add(*makeMeasurement("step", MeasurementKind::HeightDifference, {{1, 1, 0.2}, {1, 2, 0.37}}));
  auto w = makeMeasurement("corridor \"width\" 1", MeasurementKind::WallToWall,
                           {{2, 0, 1.5}, {2, 4.35, 1.5}}, 4.3512);
  w->note = "on section z=1.5";
  list.add(*w);
  return list;
}

TEST(Measurements, ValuesComeFromThePoints) {
  const auto list = sampleList();
  ASSERT_EQ(list.size(), 4u);
  EXPECT_NEAR(list.at(0).value, 0.9, 1e-12);
  EXPECT_NEAR(list.at(1).value, 3 + 4 + 2.5, 1e-12);
  EXPECT_NEAR(list.at(2).value, 0.17, 1e-12);
  EXPECT_DOUBLE_EQ(list.at(3).value, 4.3512);  // measured on wall lines, kept as given
  EXPECT_FALSE(makeMeasurement("x", MeasurementKind::Distance, {{0, 0, 0}}).ok());
  EXPECT_FALSE(makeMeasurement("x", MeasurementKind::Distance, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}).ok());
}

TEST(Measurements, UndoRedoRestoreEveryStateExactly) {
  MeasurementList list;
  std::vector<std::vector<Measurement>> states{list.items()};
  list.add(distance("a", {0, 0, 0}, {1, 0, 0}));
  states.push_back(list.items());
  list.add(distance("b", {0, 0, 0}, {0, 2, 0}));
  states.push_back(list.items());
  list.rename(0, "renamed");
  states.push_back(list.items());
  ASSERT_TRUE(list.movePoints(1, {{0, 0, 0}, {0, 0, 3}}).ok());
  EXPECT_NEAR(list.at(1).value, 3.0, 1e-12);
  states.push_back(list.items());
  list.remove(0);
  states.push_back(list.items());
  list.clear();
  states.push_back(list.items());
  ASSERT_EQ(states.size(), 7u);
  for (std::size_t i = states.size() - 1; i > 0; --i) {
    ASSERT_TRUE(list.undo());
    EXPECT_EQ(list.items(), states[i - 1]) << "after undoing to state " << i - 1;
  }
  EXPECT_FALSE(list.undo());
  for (std::size_t i = 1; i < states.size(); ++i) {
    ASSERT_TRUE(list.redo());
    EXPECT_EQ(list.items(), states[i]) << "after redoing to state " << i;
  }
  EXPECT_FALSE(list.redo());
  // A new edit after undo drops the redo branch.
  list.undo();
  list.undo();
  list.add(distance("c", {0, 0, 0}, {5, 0, 0}));
  EXPECT_FALSE(list.canRedo());
  ASSERT_EQ(list.size(), 3u);  // state 4 (two items) plus c
  EXPECT_EQ(list.at(2).name, "c");
  EXPECT_FALSE(list.movePoints(0, {{0, 0, 0}}).ok());
  EXPECT_THROW(list.remove(7), PreconditionError);
}

TEST(Measurements, JsonRoundTripIsExact) {
  const auto list = sampleList();
  const std::string path = test::scratchDir() + "/measurements.json";
  ASSERT_TRUE(list.save(path).ok());
  auto back = MeasurementList::load(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->items(), list.items());
  EXPECT_EQ(back->toJson(), list.toJson());
  EXPECT_FALSE(back->canUndo());
}

TEST(Measurements, DamagedJsonIsRefusedWithTheFileName) {
  const std::string dir = test::scratchDir();
  const std::pair<const char*, const char*> cases[] = {
      {"truncated.json", "{\"version\": 1, \"measurements\": [{\"kind\""},
      {"wrongkind.json", R"({"measurements": [{"kind": "area", "points": []}]})"},
      {"shortpoint.json", R"({"measurements": [{"kind": "distance", "points": [[1,2],[3,4,5]]}]})"},
      {"nolist.json", R"({"version": 1})"}};
  for (const auto& [name, text] : cases) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    auto r = MeasurementList::load(path);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_NE(r.error().message.find(name), std::string::npos) << r.error().message;
  }
  EXPECT_FALSE(MeasurementList::load(dir + "/missing.json").ok());
}

std::vector<std::string> splitCsvRow(const std::string& row) {
  std::vector<std::string> fields;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const char c = row[i];
    if (quoted && c == '"' && i + 1 < row.size() && row[i + 1] == '"') {
      cur += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  fields.push_back(cur);
  return fields;
}

TEST(Measurements, CsvHasOneRowPerMeasurementWithItsValueAndPoints) {
  const auto list = sampleList();
  const std::string path = test::scratchDir() + "/measurements.csv";
  ASSERT_TRUE(list.exportCsv(path).ok());
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(splitCsvRow(line));
  ASSERT_EQ(rows.size(), 1 + list.size());
  const std::size_t columns = 5 + 3 * 4 + 1;  // polyline has 4 points
  for (const auto& r : rows) EXPECT_EQ(r.size(), columns);
  EXPECT_EQ(rows[0][0], "name");
  EXPECT_EQ(rows[0][5], "x1");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& r = rows[i + 1];
    const auto& m = list.at(i);
    EXPECT_EQ(r[0], m.name);
    EXPECT_EQ(r[1], measurementKindName(m.kind));
    EXPECT_DOUBLE_EQ(std::stod(r[2]), m.value);
    EXPECT_EQ(r[3], "m");
    EXPECT_EQ(std::stoul(r[4]), m.points.size());
    for (std::size_t p = 0; p < m.points.size(); ++p) {
      EXPECT_DOUBLE_EQ(std::stod(r[5 + 3 * p + 2]), m.points[p].z());
    }
    EXPECT_EQ(r.back(), m.note);
  }
}

// A known scene: a 4 x 3 m room's walls sampled on a 2 cm grid (plus a far-away origin as
// georeferenced clouds have); snapping agrees with brute force and two snapped picks give
// the room's width.
TEST(Snapping, NearestPointAgreesWithBruteForceAndMeasuresTheRoom) {
  PointCloud cloud;
  cloud.origin = {512000.0, 4700000.0, 120.0};
  for (double z = 0; z <= 2.5; z += 0.02) {
    for (double y = 0; y <= 3.0; y += 0.02) {
      cloud.positions.emplace_back(0.0f, static_cast<float>(y), static_cast<float>(z));
      cloud.positions.emplace_back(4.0f, static_cast<float>(y), static_cast<float>(z));
    }
  }
  PointSnapper snapper(cloud, 0.05);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 4.3), w(0, 3), h(0, 2.5);
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3d query = cloud.origin + Eigen::Vector3d(u(rng), w(rng), h(rng));
    double best = 1e300;
    for (std::size_t i = 0; i < cloud.size(); ++i) best = std::min(best, (cloud.world(i) - query).norm());
    const auto s = snapper.nearest(query, 0.25);
    if (best > 0.25) {
      EXPECT_FALSE(s.has_value());
    } else {
      ASSERT_TRUE(s.has_value());
      EXPECT_NEAR(s->distance, best, 1e-9);
    }
  }
  const auto a = snapper.nearest(cloud.origin + Eigen::Vector3d(0.012, 1.507, 1.203), 0.05);
  const auto b = snapper.nearest(cloud.origin + Eigen::Vector3d(3.991, 1.493, 1.196), 0.05);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR((a->position - b->position).norm(), 4.0, 0.01);
}

}  // namespace
}  // namespace traverse::measure
