#pragma once
// Edits on a floor plan (issue 14 item 8, the window's plan view): small value operations
// that check their input first and change the plan only when they succeed. A refused edit
// returns an Invalid error of one sentence and leaves the plan exactly as it was (its
// plan.json text is the same).
//
//   bim::FloorPlan plan = ...;
//   if (auto s = bim::setWallThickness(plan, 2, 0.25); !s) show(s.error().message);
//
// Walls, openings and rooms are named by their index in the plan (0-based; the window and
// plan.json list them in this order). Offsets are metres along the wall from its start.
//
// Rooms follow the walls: a room vertex lying on a face of the edited wall (within 5 cm of
// the face, along the wall's extent) moves with that face, across the wall only — a move
// along the wall leaves rooms as they are, a thicker wall pushes its faces t/2 each way —
// and the room's area and perimeter are recomputed from its polygon (shoelace), so a room
// always states its own polygon's figures. Rooms whose vertices do not move keep their
// figures bit for bit.
//
// Walls joined at an end follow a moved wall: another wall's end within 1 mm of the moved
// wall's start or end moves with it, and its openings keep their place in the world (their
// offsets shift by the along-wall part of its start's move); the move is refused when an
// opening would then leave its wall or a joined wall would vanish. Ends of other walls on
// the moved wall's axis (T-junctions) are not moved.
//
// Deterministic, no allocation beyond the plan's own vectors; not thread-safe on one plan.
#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "bim/FloorPlan.hpp"
#include "core/Result.hpp"

namespace traverse::bim {

// Translates wall `wall`'s axis by `by` [m] (joined ends follow, rooms as above).
Status moveWall(FloorPlan& plan, std::size_t wall, const Eigen::Vector2d& by);

// Splits wall `wall` at `at` [m] from its start (strictly inside, at least 1 cm from each
// end) into the part before (index `wall`) and the part after (index wall + 1), same
// thickness and height. Openings go to the part holding them (offsets of the second part
// from the split point); an opening across the split point refuses the split.
Status splitWall(FloorPlan& plan, std::size_t wall, double at);

// Sets the wall's thickness (> 0 and at most 2 m, metres); thicknessAssumed becomes false.
Status setWallThickness(FloorPlan& plan, std::size_t wall, double thickness);

// Adds an opening to the wall, kept in offset order: width and height > 0, sill >= 0, inside
// the wall (0 <= offset, offset + width <= length, sill + height <= the wall's height) and
// not overlapping another opening along the wall. Returns the new opening's index through
// `index` when given.
Status addOpening(FloorPlan& plan, std::size_t wall, const Opening& opening,
                  std::size_t* index = nullptr);

// Moves an opening along its wall to `offset` [m] (same checks as addOpening, itself left
// out of the overlap test); the wall's openings are re-sorted by offset and the moved one's
// new index is returned through `index` when given.
Status moveOpening(FloorPlan& plan, std::size_t wall, std::size_t opening, double offset,
                   std::size_t* index = nullptr);

Status deleteOpening(FloorPlan& plan, std::size_t wall, std::size_t opening);

// A room's new name: not empty, at most 200 characters, no line break.
Status renameRoom(FloorPlan& plan, std::size_t room, const std::string& name);

}  // namespace traverse::bim
