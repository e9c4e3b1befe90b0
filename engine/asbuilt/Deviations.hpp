#pragma once
// Design versus as-built (issue 14 item 6, seed 003 Fig 16): how far every surveyed point
// lies from the design model, and which element it belongs to, summed up per element as
// "Wall 2 is 5.0 cm off its design face".
//
//   auto design = mesh::readModel("design.obj");                 // named parts = elements
//   auto r = asbuilt::compareToDesign(survey, *design, settings, progress);
//   r->elements[k].medianOffset;                                 // [m] along its normal
//
// Per point: the nearest design triangle (DesignIndex.hpp): its signed distance (+ in front
// of the face, outside the element's solid) and its element. Points farther than
// `maxDistance` from every triangle (furniture, clutter, people, what the design lacks) are
// assigned to no element and counted in `beyond`.
//
// Per element: its design normal N is the direction (up to sign) of the largest share of
// its triangles' area (a wall: across it; a slab: up), signed so that its largest component
// is positive. A point whose triangle faces along +-N (within 30 degrees) measures the
// element's offset along N: its signed distance times the sign of (triangle normal . N). A
// wall moved by d along N gives +d on both of its faces; a wall built thicker gives +t/2 on
// one and -t/2 on the other (the offsets then spread: see rms). Reported: the count of
// points, the mean and median offset along N, the rms of the signed distances (any face), and
// `off` when |median offset| > `threshold` with at least `minPoints` offset points.
//
// Registration (`registerSurvey`): the design is sampled every `sampleSpacing` metres on
// its triangles (with their normals) and the survey registered onto it with
// compare::coarseAlignment (plane-based) then compare::registerClouds (point-to-plane ICP)
// from it; ICP from the survey as it lies when `coarse` is false, or (with a warning) when
// the coarse alignment finds no planes both share. The survey is moved before measuring.
//
// Frames: the survey's world coordinates and the design's metres, the same frame (or
// registered). Threads: points are measured on `threads` workers, each into its own slot:
// the same result on any number. Progress: report()/cancelled() between blocks. Memory:
// the result's 8 bytes a point, and up to 8 more while it is summed up (one offset a point,
// and a copy of them per element for the medians).
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "compare/Registration.hpp"
#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "mesh/TriangleMesh.hpp"

namespace traverse::asbuilt {

struct DeviationSettings {
  double maxDistance = 0.3;     // [m] > 0, farther points belong to no element
  double threshold = 0.02;      // [m] > 0, an element is off beyond this median offset
  std::size_t minPoints = 30;   // offset points an element needs to be judged
  bool registerSurvey = false;  // register the survey onto the design first
  bool coarse = true;           // registration: coarse alignment first (else ICP only)
  double sampleSpacing = 0.05;  // [m] > 0, the design's sample for the registration
  compare::RegistrationSettings registration;
  int threads = 2;  // >= 1
  Status validate() const;
};

struct ElementDeviation {
  std::string name;              // the element's (mesh's) name, "element k" when unnamed
  std::size_t points = 0;        // survey points nearest to it (within maxDistance)
  std::size_t offsetPoints = 0;  // of those, on faces along +-normal
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // N, unit
  double meanOffset = 0.0;                            // [m] along N (NaN without offset points)
  double medianOffset = 0.0;                          // [m] along N (NaN without offset points)
  double rms = 0.0;           // [m] of the signed distances of its points (NaN: none)
  double meanDistance = 0.0;  // [m] mean signed distance (NaN: none)
  bool off = false;           // |medianOffset| > threshold, with >= minPoints offset points
  std::string sentence;       // "Wall 2 is 5.0 cm off its design face (towards +y)", or ""
};

struct DeviationResult {
  std::vector<float> distance;             // [m] per survey point, signed; NaN beyond maxDistance
  std::vector<int> element;                // per survey point, -1 beyond maxDistance
  std::vector<ElementDeviation> elements;  // one per design element, in the design's order
  std::size_t beyond = 0;
  std::optional<compare::Registration> registration;  // when registerSurvey
  std::vector<std::string> warnings;  // one sentence each (a coarse alignment left out)
};

// Invalid for bad settings, an empty or non-finite survey, or a design without triangles.
// With registerSurvey, `survey` is moved onto the design (compare::moveCloud) in place.
Result<DeviationResult> compareToDesign(PointCloud& survey,
                                        const std::vector<mesh::TriangleMesh>& design,
                                        const DeviationSettings& settings = {},
                                        const Progress& progress = Progress::none());

// The design's triangles sampled on a grid of `spacing` metres, each point with its
// triangle's normal (kNormal); at least one point per triangle (its centroid).
PointCloud sampleDesign(const std::vector<mesh::TriangleMesh>& design, double spacing);

// The survey for OUT.ply: its points with `scalar` "distance" (signed, NaN beyond), planeId
// = the element index (-1: none) and a colour by distance (blue behind the design face,
// white on it, red in front, saturated at 2 x threshold; grey: no element).
PointCloud deviationCloud(const PointCloud& survey, const DeviationResult& r,
                          const DeviationSettings& s);

// The per-element table as CSV (a header line, one line per element; metres) and the whole
// result as JSON text (settings, registration, elements, sentences). Both end in a newline.
std::string deviationsCsv(const DeviationResult& r);
std::string deviationsJson(const DeviationResult& r, const DeviationSettings& s,
                           const std::string& survey, const std::string& design);

}  // namespace traverse::asbuilt
