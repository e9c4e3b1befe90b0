#pragma once
// Our own validity check of an IFC4 or IFC2X3 STEP file (issue 14 item 3; no EXPRESS validator is
// packaged in Debian or npm). It parses every instance and checks:
//  - the header's FILE_SCHEMA is IFC4 or IFC2X3 (the schema the rest is checked against;
//    IFC2X3 also requires every rooted entity's IfcOwnerHistory), every line is `#id=TYPE(...)`; ids unique; every
//    #reference resolves;
//  - per entity type this check knows (every type planToIfc writes) the attribute count and
//    each attribute's kind against that schema (a reference, a real, an integer, a string,
//    an enumeration, a list, `$` only where optional, `*` where derived), and that references
//    point at entities of the expected types where it matters (placements, contexts, profiles);
//  - GlobalIds: 22 characters of IFC's base-64 alphabet, the first 0-3, unique in the file;
//  - one IfcProject with an IfcUnitAssignment holding a (prefixed) metre length unit (another
//    prefix than none is warned: Traverse writes metres) and a 3-D 'Model'
//    IfcGeometricRepresentationContext; every IfcSIUnit's name and prefix an SI one; every IfcShapeRepresentation's context present;
//  - every IfcArbitraryClosedProfileDef's IfcPolyline closed (first point = last) with >= 3
//    distinct points and a non-zero area; extrusion depths above 0;
//  - spatial structure: the site aggregated under the project, buildings under a site,
//    storeys under a building, spaces under a storey; every wall, slab, column, door and
//    window contained in a storey; every opening voids an element; a door or window that
//    fills no opening is warned (valid IFC, never what Traverse writes).
// Types it does not know are counted and reported as warnings (not checked).
#include <map>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::bim {

struct IfcCheckReport {
  std::vector<std::string> errors;    // one sentence each; empty: the file passes
  std::vector<std::string> warnings;  // e.g. types this check does not know
  std::map<std::string, std::size_t> counts;  // instances per type (upper case, "IFCWALL")
  bool ok() const { return errors.empty(); }
};

// A Format error only when the text is no STEP file at all; every finding is in the report.
Result<IfcCheckReport> checkIfc(const std::string& text);
Result<IfcCheckReport> checkIfcFile(const std::string& path);

}  // namespace traverse::bim
