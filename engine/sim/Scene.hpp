#pragma once
// A simulated building interior, as data: walls with thickness and openings, floor and
// ceiling slabs, free-standing blocks (pillars, furniture), the operator's walking path and
// the scene's named ground-truth dimensions.
//
// Frame: the scene's world frame, metres, z up, floor top at `floorZ`. Walls are vertical
// prisms around a 2D centre line; openings are measured along that line from its start.
// Scenes are read from JSON (resources/scenes/*.json holds the built-in ones, compiled into
// the library, so `loadScene("corridor-55m")` needs no installed data). The JSON schema is
// documented in resources/scenes/README.md.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::sim {

struct SceneMesh;

// Surface classes, also written as the `label` field of gt_cloud.ply.
enum class SurfaceClass : std::uint16_t {
  Unknown = 0,
  Floor = 1,
  Ceiling = 2,
  Wall = 3,
  Pillar = 4,
  Door = 5,
  Window = 6,
  Glass = 7,
  Furniture = 8,
  Person = 9,
};

const char* surfaceClassName(SurfaceClass c);  // "floor", "wall", ...
// Parses a class name; Unknown for an unknown name.
SurfaceClass surfaceClassFromName(const std::string& name);

struct Opening {
  enum class Kind { Entrance, Door, Window };
  Kind kind = Kind::Entrance;  // Entrance: empty hole; Door: closed leaf; Window: glazed pane
  double start = 0.0;          // [m] along the wall centre line from its `from` end
  double width = 0.9;          // [m]
  double sill = 0.0;           // [m] above the floor top
  double head = 2.1;           // [m] above the floor top
};

struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  // centre line [m]
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double thickness = 0.2;                          // [m]
  SurfaceClass surface = SurfaceClass::Wall;       // Wall or Glass
  std::vector<Opening> openings;                   // sorted by start, not overlapping
};

// An axis-aligned box on the floor: a pillar, a table, a vending machine.
struct Block {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  SurfaceClass surface = SurfaceClass::Furniture;
};

// A named dimension the scene guarantees, measured like a surveyor on a section: from the
// point (at.x, at.y, height) rays go both ways along `axis` to the first surfaces; the sum of
// the two distances is `value`. Vertical dimensions use axis (0, 0, 1).
struct TruthDimension {
  std::string name;      // "corridor width 1"
  double value = 0.0;    // [m], the published dimension this scene reproduces
  double height = 1.5;   // [m] above the floor top where it is measured
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit vector
  std::string source;    // "seed 000 Table 6"
  int epoch = 1;         // the first survey epoch this dimension exists in
};

// What changes between survey epochs (seed 002's repeated surveys of one place): from
// `epoch` on, `walls` and `blocks` are added, or the closed doors in `opens` stand open
// (their leaves are removed). A change is either an addition or an opening, never both.
// Its box (changeBox) is what change detection is scored against.
struct SceneChange {
  std::string name;         // "chair 1 in the corridor"
  std::string objectClass;  // what change detection should call it: "chair", "room", "door"
  int epoch = 2;
  std::vector<Wall> walls;
  std::vector<Block> blocks;
  std::vector<std::pair<std::size_t, std::size_t>> opens;  // (wall, opening) of closed doors
  Eigen::AlignedBox3d box;  // the JSON's explicit "box" (e.g. a room's volume), or empty
  bool removes() const { return !opens.empty(); }
};

// A person walking through the scene while it is surveyed (seed 000's hall "with people").
// The body is an upright elliptic cylinder on the floor, `depth` along the walking direction
// and `width` across it, `height` tall. The person walks the waypoints at `speed` from
// `offset` metres along them at the recording's first pose, then either loops (back to the
// first waypoint and on) or turns back at either end. Moving people are seen by the
// simulated sensors (RayCaster, rays with a time) but are not part of gt_cloud.ply or
// truth.json: the reference is the empty building, as a FARO scan of it would be.
struct Person {
  std::string name;
  std::vector<Eigen::Vector2d> path;  // waypoints in the floor plane [m], >= 2
  double speed = 1.2;                 // [m/s]
  double width = 0.5;                 // [m] shoulder width, across the walking direction
  double depth = 0.3;                 // [m] along the walking direction
  double height = 1.75;               // [m]
  double offset = 0.0;                // [m] along the path at the recording's start
  bool loop = false;                  // true: loop; false: back and forth
};

// A later epoch's walk (the robot also visits what was added).
struct EpochPath {
  int epoch = 2;
  std::vector<Eigen::Vector2d> path;
};

struct Scene {
  std::string name;         // "corridor-55m"
  std::string description;  // one line
  std::string source;       // which seed and table the dimensions come from
  std::vector<std::string> rigs;  // rig names, the seed's own first ("backpack-vlp16")
  double floorZ = 0.0;            // [m] floor top
  double ceilingHeight = 3.0;     // [m] ceiling underside above the floor top
  double slabThickness = 0.3;     // [m]
  std::vector<Wall> walls;
  std::vector<Block> blocks;
  std::vector<Person> people;         // walking while the scene is surveyed (may be empty)
  std::vector<Eigen::Vector2d> path;  // operator's walk, polyline in the floor plane [m]
  std::vector<std::size_t> stations;  // path vertices a stop-and-go rig scans at (empty: all)
  std::vector<TruthDimension> truth;
  int epochCount = 1;                // survey epochs the scene describes (1, 2, ...)
  int epoch = 1;                     // the epoch this geometry shows (sceneAtEpoch)
  std::vector<SceneChange> changes;  // every change of every epoch > 1, in file order
  std::vector<EpochPath> epochPaths;
  // A design model's surfaces (ModelScene.hpp): when set, the scene is these triangles and
  // has no walls, slabs or blocks of its own (walls, blocks, people and truth stay empty).
  std::shared_ptr<const SceneMesh> surfaces;

  Eigen::AlignedBox2d footprint() const;  // bounds of the walls' outer faces
};

// Parses a scene from its JSON text; `where` names the source in error messages.
Result<Scene> parseScene(const std::string& json, const std::string& where);

// The scene as surveyed at `epoch` (1..epochCount): epoch 1 is the file's base geometry;
// later epochs add every change up to theirs, walk their epoch's path and measure only the
// truth dimensions that exist by then. An Invalid error for an epoch the scene lacks.
Result<Scene> sceneAtEpoch(const Scene& scene, int epoch);

// The world box [m] of a change: its explicit box, else the union of its walls (outer
// faces, floor to ceiling), blocks and removed door leaves. `scene` is any epoch's scene.
Eigen::AlignedBox3d changeBox(const Scene& scene, const SceneChange& change);

struct SceneSummary {
  std::string name;
  std::string description;
  std::vector<std::string> rigs;
};

// The built-in scenes, in a stable order.
std::vector<SceneSummary> builtinScenes();

// A built-in scene by name, or a scene file when `nameOrPath` ends in ".json".
Result<Scene> loadScene(const std::string& nameOrPath);

// A walk: the operator's path in the floor plane [m] and the stop-and-go stations.
struct ScenePath {
  std::vector<Eigen::Vector2d> path;  // >= 2 points
  std::vector<std::size_t> stations;  // path vertices (empty: every vertex)
};

// The walk of a built-in scene (by name) or of a .json file holding the scene JSON's "path"
// and optional "stations" keys (a scene file is such a file; nothing else is needed).
Result<ScenePath> loadScenePath(const std::string& nameOrPath);

}  // namespace traverse::sim
