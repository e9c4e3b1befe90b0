#pragma once
// A small ISO 10303-21 (STEP physical file) writer for the IFC export: entity instances as
// `#id=TYPE(args);` lines, numbered in the order they are added. Not a public API.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace traverse::bim::internal {

class StepFile {
 public:
  // Adds `TYPE(args)` and returns its reference "#id".
  std::string add(const std::string& type, const std::string& args);
  // The whole file: header (FILE_SCHEMA `schema`, e.g. "IFC4", its `viewDefinition`,
  // `fileName`, `timestamp`) and the data section.
  std::string text(const std::string& fileName, const std::string& timestamp,
                   const std::string& schema, const std::string& viewDefinition) const;
  std::size_t size() const { return lines_.size(); }

 private:
  std::vector<std::string> lines_;
};

std::string stepReal(double v);                    // always with a decimal point: "2.", "0.25"
std::string stepString(const std::string& utf8);   // 'quoted', ' and \ escaped, \X2\ for non-ASCII
std::string stepList(const std::vector<std::string>& items);  // (a,b,c)
std::string stepPoint3(const Eigen::Vector3d& p);  // (x,y,z) as reals
std::string stepPoint2(const Eigen::Vector2d& p);  // (x,y)

// A valid IFC GlobalId (22 characters of the IFC base-64 alphabet, first 0-3) derived from
// `key` (deterministic: the same plan gives the same ids).
std::string ifcGuid(const std::string& key);

}  // namespace traverse::bim::internal
