#pragma once
// The semantic classes `traverse classify` learns (issue 13, seed 002 Table 1's S3DIS set).
//
// Seed 002 names 12 classes: ceiling, floor, wall, beam, column, window, door, table, chair,
// bookcase, board, clutter. The simulator labels its reference (gt_cloud.ply) by
// SurfaceClass, so a class can only be learned and scored where the simulator tells it
// apart. Seven of the twelve exist:
//   floor, ceiling, wall       the scene's slabs and walls (glass walls are wall: a wall made
//                              of glass, not an opening)
//   column                     the scenes' pillars
//   door, window               the closed door leaves and glazed panes in wall openings
//   clutter                    furniture and people
// Missing: beam and board (no scene has one), table, chair and bookcase (the scenes'
// furniture is axis-aligned boxes with no kind: a table, a chair and a bookcase are the
// same labelled `furniture`, so they are clutter here).
//
// Codes are the simulator's SurfaceClass codes of the same surfaces (sim/Scene.hpp) and the
// codes of engine/labels where both have the class (1 floor, 2 ceiling, 3 wall, 4 column =
// pillar, 8 clutter), so a labelled cloud means the same to both.
#include <array>
#include <cstdint>

namespace traverse::classify {

enum class SemanticClass : std::uint16_t {
  Unknown = 0,
  Floor = 1,
  Ceiling = 2,
  Wall = 3,
  Column = 4,
  Door = 5,
  Window = 6,
  Clutter = 8,
};

// Every class, in table order.
constexpr std::array<SemanticClass, 7> kClasses = {
    SemanticClass::Ceiling, SemanticClass::Floor, SemanticClass::Wall,   SemanticClass::Column,
    SemanticClass::Window,  SemanticClass::Door,  SemanticClass::Clutter};

// "floor", "ceiling", ...; "unknown" for any other code.
const char* className(std::uint16_t code);

// The class of a simulator SurfaceClass code (a gt_cloud.ply label): Glass -> wall,
// Furniture and Person -> clutter, Unknown and codes of no class -> 0 (left out).
std::uint16_t classOfSurface(std::uint16_t surfaceClass);

}  // namespace traverse::classify
