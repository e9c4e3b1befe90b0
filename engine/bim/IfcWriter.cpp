#include "bim/IfcWriter.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <ctime>
#include <map>

#include "bim/internal/Step.hpp"

namespace traverse::bim {
namespace {

using internal::ifcGuid;
using internal::stepList;
using internal::stepPoint2;
using internal::stepPoint3;
using internal::stepReal;
using internal::stepString;

// Builds the entities of one model; every product's GlobalId is derived from its role.
// Seconds since 1970 (UTC) of an ISO 8601 "YYYY-MM-DDTHH:MM:SS" time stamp; 0 when it is
// none (IfcTimeStamp is an integer).
long long epochSeconds(const std::string& iso) {
  std::tm t{};
  if (std::sscanf(iso.c_str(), "%d-%d-%dT%d:%d:%d", &t.tm_year, &t.tm_mon, &t.tm_mday, &t.tm_hour,
                  &t.tm_min, &t.tm_sec) != 6) {
    return 0;
  }
  t.tm_year -= 1900;
  t.tm_mon -= 1;
  return static_cast<long long>(timegm(&t));
}

class Builder {
 public:
  explicit Builder(const IfcSettings& s) : settings_(s), ifc4_(s.schema == IfcSchema::Ifc4) {}

  bool ifc4() const { return ifc4_; }

  std::string text() const {
    return f_.text(settings_.fileName, settings_.timestamp, ifcSchemaName(settings_.schema),
                   ifc4_ ? "DesignTransferView" : "CoordinationView_V2.0");
  }

  // IFC2X3 requires an owner history on every rooted entity: one for the file.
  void ownerHistory() {
    if (ifc4_) return;
    const auto person = f_.add("IFCPERSON", "$,'Traverse user',$,$,$,$,$,$");
    const auto org = f_.add("IFCORGANIZATION", "$,'Traverse',$,$,$");
    const auto user = f_.add("IFCPERSONANDORGANIZATION", person + "," + org + ",$");
    const auto app = f_.add("IFCAPPLICATION", org + ",'1','Traverse','Traverse'");
    owner_ = f_.add("IFCOWNERHISTORY", user + "," + app + ",$,.ADDED.,$,$,$," +
                                           std::to_string(epochSeconds(settings_.timestamp)));
  }

  void context() {
    origin_ = f_.add("IFCCARTESIANPOINT", stepPoint3(Eigen::Vector3d::Zero()));
    zDir_ = f_.add("IFCDIRECTION", stepPoint3(Eigen::Vector3d::UnitZ()));
    xDir_ = f_.add("IFCDIRECTION", stepPoint3(Eigen::Vector3d::UnitX()));
    identity_ = f_.add("IFCAXIS2PLACEMENT3D", origin_ + "," + zDir_ + "," + xDir_);
    const auto north = f_.add("IFCDIRECTION", stepPoint2(Eigen::Vector2d::UnitY()));
    model_ = f_.add("IFCGEOMETRICREPRESENTATIONCONTEXT",
                    "$,'Model',3," + stepReal(1e-5) + "," + identity_ + "," + north);
    body_ = f_.add("IFCGEOMETRICREPRESENTATIONSUBCONTEXT",
                   "'Body','Model',*,*,*,*," + model_ + ",$,.MODEL_VIEW.,$");
    axis_ = f_.add("IFCGEOMETRICREPRESENTATIONSUBCONTEXT",
                   "'Axis','Model',*,*,*,*," + model_ + ",$,.GRAPH_VIEW.,$");
  }

  std::string project() {
    std::vector<std::string> units;
    for (const char* u : {".LENGTHUNIT.,$,.METRE.", ".AREAUNIT.,$,.SQUARE_METRE.",
                          ".VOLUMEUNIT.,$,.CUBIC_METRE.", ".PLANEANGLEUNIT.,$,.RADIAN."}) {
      units.push_back(f_.add("IFCSIUNIT", std::string("*,") + u));
    }
    const auto assignment = f_.add("IFCUNITASSIGNMENT", stepList(units));
    return f_.add("IFCPROJECT", guid("project") + "," + owner() + "," +
                                    stepString(settings_.projectName) + ",$,$,$,$,(" + model_ +
                                    ")," + assignment);
  }

  // A local placement relative to `parent` ("$" for none) at `at`, local X along `x`.
  std::string placement(const std::string& parent, const Eigen::Vector3d& at,
                        const Eigen::Vector2d& x = Eigen::Vector2d::UnitX()) {
    const auto p = f_.add("IFCCARTESIANPOINT", stepPoint3(at));
    const auto d = f_.add("IFCDIRECTION", stepPoint3(Eigen::Vector3d(x.x(), x.y(), 0)));
    const auto a = f_.add("IFCAXIS2PLACEMENT3D", p + "," + zDir_ + "," + d);
    return f_.add("IFCLOCALPLACEMENT", parent + "," + a);
  }

  // A closed polyline (first point repeated at the end) of 2-D points.
  std::string closedPolyline(const std::vector<Eigen::Vector2d>& poly) {
    std::vector<std::string> pts;
    for (const auto& p : poly) pts.push_back(f_.add("IFCCARTESIANPOINT", stepPoint2(p)));
    pts.push_back(pts.front());
    return f_.add("IFCPOLYLINE", stepList(pts));
  }

  // 'Body': the polygon extruded up by `depth`.
  std::string body(const std::vector<Eigen::Vector2d>& poly, double depth) {
    const auto profile =
        f_.add("IFCARBITRARYCLOSEDPROFILEDEF", ".AREA.,$," + closedPolyline(poly));
    const auto solid = f_.add("IFCEXTRUDEDAREASOLID",
                              profile + "," + identity_ + "," + zDir_ + "," + stepReal(depth));
    return f_.add("IFCSHAPEREPRESENTATION", body_ + ",'Body','SweptSolid',(" + solid + ")");
  }

  std::string shape(const std::vector<std::string>& reps) {
    return f_.add("IFCPRODUCTDEFINITIONSHAPE", "$,$," + stepList(reps));
  }

  std::string axisLine(double length) {
    const auto a = f_.add("IFCCARTESIANPOINT", stepPoint2(Eigen::Vector2d::Zero()));
    const auto b = f_.add("IFCCARTESIANPOINT", stepPoint2(Eigen::Vector2d(length, 0)));
    const auto line = f_.add("IFCPOLYLINE", "(" + a + "," + b + ")");
    return f_.add("IFCSHAPEREPRESENTATION", axis_ + ",'Axis','Curve2D',(" + line + ")");
  }

  // Objects: GlobalId, OwnerHistory ($ in IFC4), Name, Description ($) then `rest`.
  std::string object(const std::string& type, const std::string& key, const std::string& name,
                     const std::string& rest) {
    return f_.add(type, guid(key) + "," + owner() + "," + stepString(name) + ",$," + rest);
  }

  std::string relation(const std::string& type, const std::string& key, const std::string& rest) {
    return f_.add(type, guid(key) + "," + owner() + ",$,$," + rest);
  }

  // IFC4's material entities have more (optional) attributes than IFC2X3's.
  std::string layerUsage(double thickness) {
    if (material_.empty()) material_ = f_.add("IFCMATERIAL", ifc4_ ? "'Wall',$,$" : "'Wall'");
    const auto layer = f_.add("IFCMATERIALLAYER", material_ + "," + stepReal(thickness) +
                                                      (ifc4_ ? ",.U.,$,$,$,$" : ",.U."));
    const auto set = f_.add("IFCMATERIALLAYERSET",
                            "(" + layer + ")," + stepString("Wall " + stepReal(thickness) + " m") +
                                (ifc4_ ? ",$" : ""));
    return f_.add("IFCMATERIALLAYERSETUSAGE", set + ",.AXIS2.,.POSITIVE.," +
                                                  stepReal(-thickness / 2) + (ifc4_ ? ",$" : ""));
  }

  // A quantity (IFC4's has a Formula more).
  std::string quantity(const char* type, const char* name, double value) {
    return f_.add(type, std::string("'") + name + "',$,$," + stepReal(value) + (ifc4_ ? ",$" : ""));
  }

  std::string add(const std::string& type, const std::string& args) { return f_.add(type, args); }
  const std::string& zDir() const { return zDir_; }

 private:
  std::string guid(const std::string& key) {
    std::string g = ifcGuid(settings_.projectName + "/" + key);
    for (int salt = 0; !guids_.emplace(g, key).second; ++salt) {  // never twice in a file
      g = ifcGuid(settings_.projectName + "/" + key + "/" + std::to_string(salt));
    }
    return "'" + g + "'";
  }

  std::string owner() const { return ifc4_ ? "$" : owner_; }

  const IfcSettings& settings_;
  const bool ifc4_;
  std::string owner_;
  internal::StepFile f_;
  std::map<std::string, std::string> guids_;
  std::string origin_, zDir_, xDir_, identity_, model_, body_, axis_, material_;
};

std::vector<Eigen::Vector2d> rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

struct StoreyProducts {
  std::vector<std::string> contained, spaces;
};

void writeWall(Builder& b, const Wall& w, std::size_t k, const std::string& storeyPlacement,
               const IfcSettings& s, StoreyProducts& out) {
  const std::string key = "wall " + std::to_string(k);
  const double len = w.length(), t = w.thickness;
  const auto pl = b.placement(storeyPlacement, {w.start.x(), w.start.y(), 0.0}, w.direction());
  const auto shape = b.shape({b.axisLine(len), b.body(rectangle(0, -t / 2, len, t / 2), w.height)});
  const auto wall =
      b.ifc4() ? b.object("IFCWALL", key, "Wall " + std::to_string(k + 1),
                          "$," + pl + "," + shape + ",$,.NOTDEFINED.")
               : b.object("IFCWALLSTANDARDCASE", key, "Wall " + std::to_string(k + 1),
                          "$," + pl + "," + shape + ",$");
  out.contained.push_back(wall);
  b.relation("IFCRELASSOCIATESMATERIAL", key + " material",
             "(" + wall + ")," + b.layerUsage(t));
  for (std::size_t j = 0; j < w.openings.size(); ++j) {
    const auto& o = w.openings[j];
    const std::string ok = key + " opening " + std::to_string(j);
    const double margin = 0.05;  // deeper than the wall on both sides: a clean cut
    const auto opl = b.placement(pl, {o.offset, 0.0, o.sill});
    const auto oshape = b.shape({b.body(rectangle(0, -t / 2 - margin, o.width, t / 2 + margin),
                                        o.height)});
    const auto opening = b.object("IFCOPENINGELEMENT", ok, "Opening",
                                  "$," + opl + "," + oshape + (b.ifc4() ? ",$,.OPENING." : ",$"));
    b.relation("IFCRELVOIDSELEMENT", ok + " voids", wall + "," + opening);
    if (o.kind == Opening::Kind::Passage) continue;
    const double leaf = std::min(s.leafThickness, t);
    const auto fpl = b.placement(opl, {0.0, 0.0, 0.0});
    const auto fshape = b.shape({b.body(rectangle(0, -leaf / 2, o.width, leaf / 2), o.height)});
    const bool door = o.kind == Opening::Kind::Door;
    const std::string sizes = stepReal(o.height) + "," + stepReal(o.width);
    const std::string types = !b.ifc4() ? ""
                              : door    ? ",.DOOR.,.SINGLE_SWING_LEFT.,$"
                                        : ",.WINDOW.,.SINGLE_PANEL.,$";
    const auto filling = b.object(door ? "IFCDOOR" : "IFCWINDOW", ok + (door ? " door" : " window"),
                                  door ? "Door" : "Window",
                                  "$," + fpl + "," + fshape + ",$," + sizes + types);
    b.relation("IFCRELFILLSELEMENT", ok + " fills", opening + "," + filling);
    out.contained.push_back(filling);
  }
}

void writeRoom(Builder& b, const Room& r, std::size_t k, const std::string& storeyPlacement,
               const IfcSettings& s, StoreyProducts& out) {
  const std::string key = "room " + std::to_string(k);
  const auto pl = b.placement(storeyPlacement, Eigen::Vector3d::Zero());
  const auto space = b.object("IFCSPACE", key, r.name,
                              "$," + pl + "," + b.shape({b.body(r.polygon, r.height)}) + "," +
                                  stepString(r.name) +
                                  (b.ifc4() ? ",.ELEMENT.,.SPACE.,$" : ",.ELEMENT.,.INTERNAL.,$"));
  out.spaces.push_back(space);
  const auto area = b.quantity("IFCQUANTITYAREA", "NetFloorArea", r.area);
  const auto per = b.quantity("IFCQUANTITYLENGTH", "GrossPerimeter", r.perimeter);
  const auto h = b.quantity("IFCQUANTITYLENGTH", "Height", r.height);
  const auto vol = b.quantity("IFCQUANTITYVOLUME", "NetVolume", r.area * r.height);
  const auto qto = b.object("IFCELEMENTQUANTITY", key + " quantities",
                            b.ifc4() ? "Qto_SpaceBaseQuantities" : "BaseQuantities",
                            "$,(" + area + "," + per + "," + h + "," + vol + ")");
  b.relation("IFCRELDEFINESBYPROPERTIES", key + " defines", "(" + space + ")," + qto);
  for (const bool ceiling : {false, true}) {
    const double z = ceiling ? r.height : -s.slabThickness;
    const auto spl = b.placement(storeyPlacement, {0.0, 0.0, z});
    const auto slab = b.object("IFCSLAB", key + (ceiling ? " ceiling" : " floor"),
                               (ceiling ? "Ceiling of " : "Floor of ") + r.name,
                               "$," + spl + "," + b.shape({b.body(r.polygon, s.slabThickness)}) +
                                   ",$,.FLOOR.");
    out.contained.push_back(slab);
  }
}

}  // namespace

const char* ifcSchemaName(IfcSchema s) { return s == IfcSchema::Ifc4 ? "IFC4" : "IFC2X3"; }

Result<IfcSchema> ifcSchemaFromName(const std::string& name) {
  std::string u = name;
  std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::toupper(c); });
  if (u == "IFC4") return IfcSchema::Ifc4;
  if (u == "IFC2X3") return IfcSchema::Ifc2x3;
  return Error::invalid("the IFC schema '" + name + "' is none of IFC4, IFC2X3");
}

Result<std::string> planToIfc(const FloorPlan& plan, const IfcSettings& settings) {
  if (plan.storeys.empty()) return Error::invalid("the plan has no storey to write");
  if (plan.walls.empty()) return Error::invalid("the plan has no wall to write");
  if (!(settings.slabThickness > 0) || !(settings.leafThickness > 0)) {
    return Error::invalid("slab and leaf thickness must be above 0");
  }
  Builder b(settings);
  b.ownerHistory();
  b.context();
  const auto project = b.project();
  const auto sitePl = b.placement("$", Eigen::Vector3d::Zero());
  const auto site = b.object("IFCSITE", "site", "Site", "$," + sitePl + ",$,$,.ELEMENT.,$,$,$,$,$");
  const auto buildingPl = b.placement(sitePl, Eigen::Vector3d::Zero());
  const auto building = b.object("IFCBUILDING", "building", "Building",
                                 "$," + buildingPl + ",$,$,.ELEMENT.,$,$,$");
  b.relation("IFCRELAGGREGATES", "project site", project + ",(" + site + ")");
  b.relation("IFCRELAGGREGATES", "site building", site + ",(" + building + ")");
  std::vector<std::string> storeys;
  const Storey& st = plan.storeys.front();  // one storey per plan for now
  const auto storeyPl = b.placement(buildingPl, {0.0, 0.0, st.floor});
  const auto storey = b.object("IFCBUILDINGSTOREY", "storey 0", st.name,
                               "$," + storeyPl + ",$,$,.ELEMENT.," + stepReal(st.floor));
  b.relation("IFCRELAGGREGATES", "building storeys", building + ",(" + storey + ")");
  StoreyProducts products;
  for (std::size_t k = 0; k < plan.walls.size(); ++k) {
    writeWall(b, plan.walls[k], k, storeyPl, settings, products);
  }
  for (std::size_t k = 0; k < plan.rooms.size(); ++k) {
    writeRoom(b, plan.rooms[k], k, storeyPl, settings, products);
  }
  for (std::size_t k = 0; k < plan.columns.size(); ++k) {
    const auto& c = plan.columns[k];
    const auto pl = b.placement(storeyPl, Eigen::Vector3d::Zero());
    products.contained.push_back(
        b.object("IFCCOLUMN", "column " + std::to_string(k), "Column " + std::to_string(k + 1),
                 "$," + pl + "," + b.shape({b.body(c.polygon, c.height)}) +
                     (b.ifc4() ? ",$,.COLUMN." : ",$")));
  }
  b.relation("IFCRELCONTAINEDINSPATIALSTRUCTURE", "storey 0 contains",
             stepList(products.contained) + "," + storey);
  if (!products.spaces.empty()) {
    b.relation("IFCRELAGGREGATES", "storey 0 spaces", storey + "," + stepList(products.spaces));
  }
  return b.text();
}

}  // namespace traverse::bim
