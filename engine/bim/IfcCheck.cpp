#include "bim/IfcCheck.hpp"

#include <cctype>
#include <cstring>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/TextFile.hpp"

namespace traverse::bim {
namespace {

struct Value {
  enum class Kind { Null, Derived, Ref, String, Enum, Int, Real, List, Typed } kind = Kind::Null;
  std::string text;   // string contents, enum name, typed value's type
  long long ref = 0;  // #id
  double number = 0;
  std::vector<Value> items;  // list items, the typed value's argument
};

struct Instance {
  std::string type;
  std::vector<Value> args;
  std::size_t line = 0;
};

// Parses the argument list after "TYPE(" up to its ")" at `pos`; false on a syntax error.
class ArgParser {
 public:
  explicit ArgParser(const std::string& s) : s_(s) {}
  bool list(std::size_t& pos, std::vector<Value>& out) {  // s_[pos] == '('
    ++pos;
    skip(pos);
    if (pos < s_.size() && s_[pos] == ')') return ++pos, true;
    while (pos < s_.size()) {
      Value v;
      if (!value(pos, v)) return false;
      out.push_back(std::move(v));
      skip(pos);
      if (pos >= s_.size()) return false;
      if (s_[pos] == ')') return ++pos, true;
      if (s_[pos] != ',') return false;
      ++pos;
    }
    return false;
  }

 private:
  void skip(std::size_t& pos) const {
    while (pos < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos]))) ++pos;
  }
  bool value(std::size_t& pos, Value& v) {
    skip(pos);
    if (pos >= s_.size()) return false;
    const char c = s_[pos];
    if (c == '$') return v.kind = Value::Kind::Null, ++pos, true;
    if (c == '*') return v.kind = Value::Kind::Derived, ++pos, true;
    if (c == '(') return v.kind = Value::Kind::List, list(pos, v.items);
    if (c == '#') {
      std::size_t end = pos + 1;
      while (end < s_.size() && std::isdigit(static_cast<unsigned char>(s_[end]))) ++end;
      if (end == pos + 1) return false;
      v.kind = Value::Kind::Ref;
      v.ref = std::stoll(s_.substr(pos + 1, end - pos - 1));
      pos = end;
      return true;
    }
    if (c == '\'') {
      v.kind = Value::Kind::String;
      for (++pos; pos < s_.size(); ++pos) {
        if (s_[pos] == '\'') {
          if (pos + 1 < s_.size() && s_[pos + 1] == '\'') {
            v.text += '\'';
            ++pos;
            continue;
          }
          return ++pos, true;
        }
        v.text += s_[pos];
      }
      return false;
    }
    if (c == '.') {
      const auto end = s_.find('.', pos + 1);
      if (end == std::string::npos) return false;
      v.kind = Value::Kind::Enum;
      v.text = s_.substr(pos + 1, end - pos - 1);
      pos = end + 1;
      return true;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+') {
      std::size_t end = pos + 1;
      while (end < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[end])) ||
                                 std::strchr(".eE+-", s_[end]) != nullptr)) {
        ++end;
      }
      const std::string t = s_.substr(pos, end - pos);
      v.kind = t.find_first_of(".eE") == std::string::npos ? Value::Kind::Int : Value::Kind::Real;
      try {
        v.number = std::stod(t);
      } catch (const std::exception&) {
        return false;
      }
      pos = end;
      return true;
    }
    if (std::isalpha(static_cast<unsigned char>(c))) {  // typed value: IFCLABEL('x')
      std::size_t end = pos;
      while (end < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[end])) || s_[end] == '_')) {
        ++end;
      }
      if (end >= s_.size() || s_[end] != '(') return false;
      v.kind = Value::Kind::Typed;
      v.text = s_.substr(pos, end - pos);
      pos = end;
      return list(pos, v.items);
    }
    return false;
  }
  const std::string& s_;
};

// IFC4 attribute kinds per entity, in order. G GlobalId, S/s string, R/r reference, F/f real,
// I/i integer, E/e enumeration, L/l list, D derived (*); lower case: optional ($ allowed).
const std::map<std::string, std::string>& ifc4Schema() {
  static const std::map<std::string, std::string> s = {
      {"IFCPROJECT", "Grssssslr"},
      {"IFCSIUNIT", "DEeE"},
      {"IFCUNITASSIGNMENT", "L"},
      {"IFCGEOMETRICREPRESENTATIONCONTEXT", "ssIfRr"},
      {"IFCGEOMETRICREPRESENTATIONSUBCONTEXT", "ssDDDDRfEs"},
      {"IFCCARTESIANPOINT", "L"},
      {"IFCDIRECTION", "L"},
      {"IFCAXIS2PLACEMENT3D", "Rrr"},
      {"IFCAXIS2PLACEMENT2D", "Rr"},
      {"IFCLOCALPLACEMENT", "rR"},
      {"IFCSITE", "Grsssrrsellfsr"},
      {"IFCBUILDING", "Grsssrrseffr"},
      {"IFCBUILDINGSTOREY", "Grsssrrsef"},
      {"IFCRELAGGREGATES", "GrssRL"},
      {"IFCRELCONTAINEDINSPATIALSTRUCTURE", "GrssLR"},
      {"IFCWALL", "Grsssrrse"},
      {"IFCSLAB", "Grsssrrse"},
      {"IFCCOLUMN", "Grsssrrse"},
      {"IFCOPENINGELEMENT", "Grsssrrse"},
      {"IFCDOOR", "Grsssrrsffees"},
      {"IFCWINDOW", "Grsssrrsffees"},
      {"IFCSPACE", "Grsssrrseef"},
      {"IFCRELVOIDSELEMENT", "GrssRR"},
      {"IFCRELFILLSELEMENT", "GrssRR"},
      {"IFCPRODUCTDEFINITIONSHAPE", "ssL"},
      {"IFCSHAPEREPRESENTATION", "RssL"},
      {"IFCPOLYLINE", "L"},
      {"IFCARBITRARYCLOSEDPROFILEDEF", "EsR"},
      {"IFCEXTRUDEDAREASOLID", "RrRF"},
      {"IFCMATERIAL", "Sss"},
      {"IFCMATERIALLAYER", "rFesssi"},
      {"IFCMATERIALLAYERSET", "Lss"},
      {"IFCMATERIALLAYERSETUSAGE", "REEFf"},
      {"IFCRELASSOCIATESMATERIAL", "GrssLR"},
      {"IFCELEMENTQUANTITY", "GrsssL"},
      {"IFCQUANTITYAREA", "SsrFs"},
      {"IFCQUANTITYLENGTH", "SsrFs"},
      {"IFCQUANTITYVOLUME", "SsrFs"},
      {"IFCRELDEFINESBYPROPERTIES", "GrssLR"},
      {"IFCWALLSTANDARDCASE", "Grsssrrse"},
      {"IFCOWNERHISTORY", "RReeirrI"},
      {"IFCPERSON", "ssslllll"},
      {"IFCORGANIZATION", "sSsll"},
      {"IFCPERSONANDORGANIZATION", "RRl"},
      {"IFCAPPLICATION", "RSSS"},
  };
  return s;
}

// IFC2X3 (TC1): every rooted entity's OwnerHistory is required, spatial elements' composition
// type too; walls, openings, columns, doors and windows have no predefined (operation)
// types; materials, layers and quantities have fewer attributes; a space says internal or
// external. Everything else is as in IFC4.
const std::map<std::string, std::string>& ifc2x3Schema() {
  static const std::map<std::string, std::string> s = [] {
    std::map<std::string, std::string> m = ifc4Schema();
    for (auto& [type, spec] : m) {
      if (spec.rfind("Gr", 0) == 0) spec[1] = 'R';
    }
    const std::map<std::string, std::string> differ = {
        {"IFCPROJECT", "GRsssssLR"},
        {"IFCSITE", "GRsssrrsEllfsr"},
        {"IFCBUILDING", "GRsssrrsEffr"},
        {"IFCBUILDINGSTOREY", "GRsssrrsEf"},
        {"IFCWALL", "GRsssrrs"},
        {"IFCWALLSTANDARDCASE", "GRsssrrs"},
        {"IFCCOLUMN", "GRsssrrs"},
        {"IFCOPENINGELEMENT", "GRsssrrs"},
        {"IFCDOOR", "GRsssrrsff"},
        {"IFCWINDOW", "GRsssrrsff"},
        {"IFCSPACE", "GRsssrrsEEf"},
        {"IFCMATERIAL", "S"},
        {"IFCMATERIALLAYER", "rFe"},
        {"IFCMATERIALLAYERSET", "Ls"},
        {"IFCMATERIALLAYERSETUSAGE", "REEF"},
        {"IFCQUANTITYAREA", "SsrF"},
        {"IFCQUANTITYLENGTH", "SsrF"},
        {"IFCQUANTITYVOLUME", "SsrF"},
        {"IFCOWNERHISTORY", "RReEirrI"},
    };
    for (const auto& [type, spec] : differ) m[type] = spec;
    return m;
  }();
  return s;
}



// (type, attribute) -> the types a reference there may point at.
const std::map<std::pair<std::string, int>, std::set<std::string>>& targets() {
  static const std::set<std::string> placement = {"IFCLOCALPLACEMENT"};
  static const std::set<std::string> shape = {"IFCPRODUCTDEFINITIONSHAPE"};
  static const std::set<std::string> context = {"IFCGEOMETRICREPRESENTATIONCONTEXT",
                                                "IFCGEOMETRICREPRESENTATIONSUBCONTEXT"};
  static const std::map<std::pair<std::string, int>, std::set<std::string>> t = [] {
    std::map<std::pair<std::string, int>, std::set<std::string>> m;
    for (const char* p : {"IFCSITE", "IFCBUILDING", "IFCBUILDINGSTOREY", "IFCWALL",
                          "IFCWALLSTANDARDCASE", "IFCSLAB", "IFCCOLUMN", "IFCOPENINGELEMENT",
                          "IFCDOOR", "IFCWINDOW", "IFCSPACE"}) {
      m[{p, 5}] = placement;
      m[{p, 6}] = shape;
    }
    m[{"IFCLOCALPLACEMENT", 0}] = placement;
    m[{"IFCLOCALPLACEMENT", 1}] = {"IFCAXIS2PLACEMENT3D"};
    m[{"IFCAXIS2PLACEMENT3D", 0}] = {"IFCCARTESIANPOINT"};
    m[{"IFCAXIS2PLACEMENT3D", 1}] = {"IFCDIRECTION"};
    m[{"IFCAXIS2PLACEMENT3D", 2}] = {"IFCDIRECTION"};
    m[{"IFCSHAPEREPRESENTATION", 0}] = context;
    m[{"IFCGEOMETRICREPRESENTATIONSUBCONTEXT", 6}] = {"IFCGEOMETRICREPRESENTATIONCONTEXT"};
    m[{"IFCARBITRARYCLOSEDPROFILEDEF", 2}] = {"IFCPOLYLINE"};
    m[{"IFCEXTRUDEDAREASOLID", 0}] = {"IFCARBITRARYCLOSEDPROFILEDEF", "IFCRECTANGLEPROFILEDEF"};
    m[{"IFCEXTRUDEDAREASOLID", 1}] = {"IFCAXIS2PLACEMENT3D"};
    m[{"IFCEXTRUDEDAREASOLID", 2}] = {"IFCDIRECTION"};
    m[{"IFCPROJECT", 8}] = {"IFCUNITASSIGNMENT"};
    m[{"IFCRELVOIDSELEMENT", 5}] = {"IFCOPENINGELEMENT"};
    m[{"IFCRELFILLSELEMENT", 4}] = {"IFCOPENINGELEMENT"};
    m[{"IFCMATERIALLAYERSETUSAGE", 0}] = {"IFCMATERIALLAYERSET"};
    return m;
  }();
  return t;
}

bool validGuid(const std::string& g) {
  static const std::string alphabet =
      "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
  if (g.size() != 22 || alphabet.find(g[0]) > 3) return false;
  for (char c : g) {
    if (alphabet.find(c) == std::string::npos) return false;
  }
  return true;
}

class Checker {
 public:
  IfcCheckReport report;
  std::string schemaName = "IFC4";
  const std::map<std::string, std::string>* schema = &ifc4Schema();
  std::map<long long, Instance> inst;

  void error(const std::string& m) {
    if (report.errors.size() < 200) report.errors.push_back(m);
  }
  static std::string name(long long id, const Instance& i) {
    return "#" + std::to_string(id) + " " + i.type;
  }
  const Instance* at(const Value& v) const {
    if (v.kind != Value::Kind::Ref) return nullptr;
    auto it = inst.find(v.ref);
    return it == inst.end() ? nullptr : &it->second;
  }

  void attributes(long long id, const Instance& i) {
    auto it = schema->find(i.type);
    if (it == schema->end()) return;
    const std::string& spec = it->second;
    if (i.args.size() != spec.size()) {
      error(name(id, i) + " has " + std::to_string(i.args.size()) + " attributes, " + schemaName + " has " +
            std::to_string(spec.size()));
      return;
    }
    for (std::size_t k = 0; k < spec.size(); ++k) {
      const Value& v = i.args[k];
      const char c = spec[k];
      const bool optional = std::islower(static_cast<unsigned char>(c)) != 0;
      const char want = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const std::string where = name(id, i) + " attribute " + std::to_string(k + 1);
      if (v.kind == Value::Kind::Null) {
        if (!optional) error(where + " is required but $");
        continue;
      }
      using K = Value::Kind;
      bool ok = false;
      switch (want) {
        case 'G': ok = v.kind == K::String && validGuid(v.text); break;
        case 'S': ok = v.kind == K::String; break;
        case 'R': ok = v.kind == K::Ref; break;
        case 'F': ok = v.kind == K::Real; break;
        case 'I': ok = v.kind == K::Int; break;
        case 'E': ok = v.kind == K::Enum; break;
        case 'L': ok = v.kind == K::List; break;
        case 'D': ok = v.kind == K::Derived; break;
        default: break;
      }
      if (!ok) {
        error(where + (want == 'G' ? " is no valid 22-character GlobalId"
                                   : " is not of the kind " + schemaName + " expects"));
        continue;
      }
      if (want == 'G' && !guids_.insert(v.text).second) {
        error(name(id, i) + " repeats the GlobalId " + v.text);
      }
      auto t = targets().find({i.type, static_cast<int>(k)});
      const Instance* target = at(v);
      if (t != targets().end() && target != nullptr && t->second.count(target->type) == 0) {
        error(where + " points at " + target->type + ", not at what " + schemaName +
              " expects there");
      }
      if (spec[0] == 'G' && k == 1 && target != nullptr && target->type != "IFCOWNERHISTORY") {
        error(where + " points at " + target->type + ", not at an IfcOwnerHistory");
      }
    }
  }

  // Every #reference anywhere resolves.
  void references(long long id, const Instance& i, const std::vector<Value>& vs) {
    for (const auto& v : vs) {
      if (v.kind == Value::Kind::Ref && inst.count(v.ref) == 0) {
        error(name(id, i) + " refers to #" + std::to_string(v.ref) + ", which is not in the file");
      }
      if (v.kind == Value::Kind::List || v.kind == Value::Kind::Typed) references(id, i, v.items);
    }
  }

  std::vector<double> coords(const Value& ref) const {
    std::vector<double> out;
    const Instance* p = at(ref);
    if (p == nullptr || p->type != "IFCCARTESIANPOINT" || p->args.empty()) return out;
    for (const auto& c : p->args[0].items) out.push_back(c.number);
    return out;
  }

  void profile(long long id, const Instance& i) {
    if (i.args.size() != 3) return;
    const Instance* poly = at(i.args[2]);
    if (poly == nullptr || poly->type != "IFCPOLYLINE" || poly->args.size() != 1) return;
    const auto& pts = poly->args[0].items;
    if (pts.size() < 4 || coords(pts.front()) != coords(pts.back())) {
      error(name(id, i) + " outline is not closed (its first point must be its last)");
      return;
    }
    double area = 0;
    std::set<std::vector<double>> distinct;
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const auto a = coords(pts[k]), b = coords(pts[k + 1]);
      if (a.size() != 2 || b.size() != 2) {
        error(name(id, i) + " outline needs 2-D points");
        return;
      }
      distinct.insert(a);
      area += a[0] * b[1] - b[0] * a[1];
    }
    if (distinct.size() < 3 || std::abs(area) < 1e-12) {
      error(name(id, i) + " outline encloses no area");
    }
  }

  void structure() {
    std::map<long long, long long> parent;  // aggregated object -> whole
    std::set<long long> contained, voids, fills;
    for (const auto& [id, i] : inst) {
      if (i.args.size() != 6) continue;
      if (i.type == "IFCRELAGGREGATES") {
        for (const auto& v : i.args[5].items) parent[v.ref] = i.args[4].ref;
      } else if (i.type == "IFCRELCONTAINEDINSPATIALSTRUCTURE") {
        for (const auto& v : i.args[4].items) contained.insert(v.ref);
      } else if (i.type == "IFCRELVOIDSELEMENT") {
        voids.insert(i.args[5].ref);
      } else if (i.type == "IFCRELFILLSELEMENT") {
        fills.insert(i.args[5].ref);
      }
    }
    const std::map<std::string, std::string> whole = {{"IFCSITE", "IFCPROJECT"},
                                                      {"IFCBUILDING", "IFCSITE"},
                                                      {"IFCBUILDINGSTOREY", "IFCBUILDING"},
                                                      {"IFCSPACE", "IFCBUILDINGSTOREY"}};
    for (const auto& [id, i] : inst) {
      auto w = whole.find(i.type);
      if (w != whole.end()) {
        auto p = parent.find(id);
        const Instance* up = p == parent.end() ? nullptr : &inst[p->second];
        if (up == nullptr || up->type != w->second) {
          error(name(id, i) + " is not aggregated under an " + w->second);
        }
      }
      static const std::set<std::string> elements = {"IFCWALL", "IFCWALLSTANDARDCASE", "IFCSLAB",
                                                     "IFCCOLUMN", "IFCDOOR", "IFCWINDOW"};
      if (elements.count(i.type) && !contained.count(id) && !parent.count(id)) {
        error(name(id, i) + " is in no spatial structure (IfcRelContainedInSpatialStructure)");
      }
      if (i.type == "IFCOPENINGELEMENT" && !voids.count(id)) {
        error(name(id, i) + " voids no element (IfcRelVoidsElement)");
      }
      if ((i.type == "IFCDOOR" || i.type == "IFCWINDOW") && !fills.count(id)) {
        // Valid IFC (a window may stand free), but never what Traverse writes.
        report.warnings.push_back(name(id, i) + " fills no opening (IfcRelFillsElement)");
      }
    }
  }

  void project() {
    static const std::set<std::string> unitNames = {
        "AMPERE", "BECQUEREL", "CANDELA", "COULOMB", "CUBIC_METRE", "DEGREE_CELSIUS", "FARAD",
        "GRAM", "GRAY", "HENRY", "HERTZ", "JOULE", "KELVIN", "LUMEN", "LUX", "METRE", "MOLE",
        "NEWTON", "OHM", "PASCAL", "RADIAN", "SECOND", "SIEMENS", "SIEVERT", "SQUARE_METRE",
        "STERADIAN", "TESLA", "VOLT", "WATT", "WEBER"};
    static const std::set<std::string> prefixes = {"EXA", "PETA", "TERA", "GIGA", "MEGA",
                                                   "KILO", "HECTO", "DECA", "DECI", "CENTI",
                                                   "MILLI", "MICRO", "NANO", "PICO", "FEMTO",
                                                   "ATTO"};
    std::size_t projects = 0;
    bool length = false, model = false;
    for (const auto& [id, i] : inst) {
      if (i.type == "IFCPROJECT") ++projects;
      if (i.type == "IFCSIUNIT" && i.args.size() == 4) {
        const bool prefixed = i.args[2].kind == Value::Kind::Enum;
        if (!unitNames.count(i.args[3].text) || (prefixed && !prefixes.count(i.args[2].text))) {
          error(name(id, i) + " is no SI unit (" + (prefixed ? i.args[2].text + " " : "") +
                i.args[3].text + ")");
        } else if (i.args[1].text == "LENGTHUNIT" && i.args[3].text == "METRE") {
          length = true;
          if (prefixed) {  // valid IFC, but not what Traverse writes
            report.warnings.push_back("lengths are in " + i.args[2].text + " METRE, not metres");
          }
        }
      }
      if (i.type == "IFCGEOMETRICREPRESENTATIONCONTEXT" && i.args.size() == 6 &&
          i.args[1].text == "Model" && i.args[2].number == 3) {
        model = true;
      }
      if (i.type == "IFCEXTRUDEDAREASOLID" && i.args.size() == 4 && !(i.args[3].number > 0)) {
        error(name(id, i) + " has no positive depth");
      }
    }
    if (projects != 1) error("the file has " + std::to_string(projects) + " IfcProject, not 1");
    if (!length) error("no length unit is a metre (IfcSIUnit LENGTHUNIT METRE)");
    if (!model) error("no 3-D 'Model' IfcGeometricRepresentationContext");
  }

 private:
  std::set<std::string> guids_;
};

}  // namespace

Result<IfcCheckReport> checkIfc(const std::string& text) {
  if (text.rfind("ISO-10303-21;", 0) != 0) {
    return Error::format("is no IFC file (a STEP file starts with ISO-10303-21;)");
  }
  Checker c;
  const auto schemaAt = text.find("FILE_SCHEMA");
  const auto schemaEnd = schemaAt == std::string::npos ? schemaAt : text.find(';', schemaAt);
  const std::string header =
      schemaAt == std::string::npos ? std::string() : text.substr(schemaAt, schemaEnd - schemaAt);
  if (header.find("'IFC2X3'") != std::string::npos) {
    c.schemaName = "IFC2X3";
    c.schema = &ifc2x3Schema();
  } else if (header.find("'IFC4'") == std::string::npos) {
    c.error("the header's FILE_SCHEMA is neither IFC4 nor IFC2X3");
  }
  const auto data = text.find("\nDATA;");
  if (data == std::string::npos) return Error::format("has no DATA section");
  // Instances end at ';' outside strings.
  std::size_t pos = data + 6, line = 0;
  std::string stmt;
  bool inString = false;
  for (; pos < text.size(); ++pos) {
    const char ch = text[pos];
    if (ch == '\'') inString = !inString;
    if (ch == '\n') ++line;
    if (ch != ';' || inString) {
      if (ch != '\n' && ch != '\r') stmt += ch;
      continue;
    }
    const auto b = stmt.find_first_not_of(" \t");
    if (b == std::string::npos) {
      stmt.clear();
      continue;
    }
    stmt = stmt.substr(b);
    if (stmt == "ENDSEC") break;
    const auto eq = stmt.find('=');
    const auto open = stmt.find('(');
    if (stmt[0] != '#' || eq == std::string::npos || open == std::string::npos || open < eq) {
      c.error("line " + std::to_string(line + 1) + " is no #id=TYPE(...) instance");
      stmt.clear();
      continue;
    }
    long long id = 0;
    try {
      id = std::stoll(stmt.substr(1, eq - 1));
    } catch (const std::exception&) {
      c.error("line " + std::to_string(line + 1) + " has no numeric #id");
    }
    Instance in;
    in.line = line + 1;
    in.type = stmt.substr(eq + 1, open - eq - 1);
    for (auto& ch2 : in.type) ch2 = static_cast<char>(std::toupper(static_cast<unsigned char>(ch2)));
    std::size_t p = open;
    ArgParser parser(stmt);
    if (!parser.list(p, in.args)) {
      c.error("#" + std::to_string(id) + " " + in.type + " cannot be parsed");
    }
    if (c.inst.count(id)) c.error("#" + std::to_string(id) + " is defined twice");
    ++c.report.counts[in.type];
    c.inst[id] = std::move(in);
    stmt.clear();
  }
  if (c.inst.empty()) return Error::format("has no instances in its DATA section");
  std::set<std::string> unknown;
  for (const auto& [id, i] : c.inst) {
    if (!c.schema->count(i.type)) unknown.insert(i.type);
    c.references(id, i, i.args);
    c.attributes(id, i);
    if (i.type == "IFCARBITRARYCLOSEDPROFILEDEF") c.profile(id, i);
  }
  for (const auto& u : unknown) c.report.warnings.push_back(u + " is not checked (unknown here)");
  c.project();
  c.structure();
  return std::move(c.report);
}

Result<IfcCheckReport> checkIfcFile(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return text.error();
  auto r = checkIfc(*text);
  if (!r) return Error::format(path + ": " + r.error().message);
  return r;
}

}  // namespace traverse::bim
