// The one translation unit that includes IFC++ and carve (their headers are heavy: the
// geometry converter is header-only and pulls in every entity it meshes).
#include "mesh/IfcModel.hpp"
#include "core/TextFile.hpp"

#include <ifcpp/IFC4/include/IfcDoor.h>
#include <ifcpp/IFC4/include/IfcElement.h>
#include <ifcpp/IFC4/include/IfcFeatureElement.h>
#include <ifcpp/IFC4/include/IfcFurnishingElement.h>
#include <ifcpp/IFC4/include/IfcGloballyUniqueId.h>
#include <ifcpp/IFC4/include/IfcLabel.h>
#include <ifcpp/IFC4/include/IfcRelAggregates.h>
#include <ifcpp/IFC4/include/IfcRelVoidsElement.h>
#include <ifcpp/IFC4/include/IfcVirtualElement.h>
#include <ifcpp/IFC4/include/IfcWindow.h>
#include <ifcpp/geometry/Carve/GeometryConverter.h>
#include <ifcpp/model/BuildingModel.h>
#include <ifcpp/model/UnitConverter.h>
#include <ifcpp/reader/ReaderSTEP.h>

#include <algorithm>
#include <cctype>
#include <clocale>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <unordered_set>

namespace traverse::mesh {
namespace {

constexpr std::size_t kMaxWarnings = 8;  // IFC++ messages kept; the rest are counted

std::string utf8(const std::wstring& w) {
  std::string out;
  for (const wchar_t wc : w) {
    const auto c = static_cast<unsigned long>(wc);
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xc0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3f));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xe0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (c & 0x3f));
    } else {
      out += static_cast<char>(0xf0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3f));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (c & 0x3f));
    }
  }
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// IFC++ decodes STEP strings into wide strings with the C library's multibyte functions:
// they need a UTF-8 character type. Set for the read, the caller's restored after. The
// locale is the process's: one IFC read at a time holds it (a second waits), so two reads
// on two threads never restore each other's setting halfway.
class Utf8Ctype {
 public:
  Utf8Ctype() : lock_(mutex()) {
    const char* now = std::setlocale(LC_CTYPE, nullptr);
    previous_ = now ? now : "C";
    if (!std::setlocale(LC_CTYPE, "C.UTF-8")) std::setlocale(LC_CTYPE, "en_US.UTF-8");
  }
  ~Utf8Ctype() { std::setlocale(LC_CTYPE, previous_.c_str()); }
  Utf8Ctype(const Utf8Ctype&) = delete;
  Utf8Ctype& operator=(const Utf8Ctype&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::string previous_;
};

// IFC++'s status messages: warnings and errors kept (once each), progress dropped.
struct Messages {
  std::vector<std::string> texts;
  std::set<std::string> seen;
  std::size_t more = 0;

  static void receive(void* self, shared_ptr<StatusCallback::Message> m) {
    if (!m) return;
    using T = StatusCallback::MessageType;
    if (m->m_message_type != T::MESSAGE_TYPE_WARNING &&
        m->m_message_type != T::MESSAGE_TYPE_ERROR) {
      return;
    }
    auto& me = *static_cast<Messages*>(self);
    std::string text = utf8(m->m_message_text);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    if (m->m_entity) text += " (#" + std::to_string(m->m_entity->m_entity_id) + ")";
    if (text.empty() || !me.seen.insert(text).second) return;
    if (me.texts.size() < kMaxWarnings) {
      me.texts.push_back(std::move(text));
    } else {
      ++me.more;
    }
  }
};

// "IfcWallStandardCase" -> "Wall", "IfcStairFlight" -> "Stair flight".
std::string kindOf(const std::string& ifcClass) {
  std::string c = ifcClass.rfind("Ifc", 0) == 0 ? ifcClass.substr(3) : ifcClass;
  for (const char* suffix : {"StandardCase", "ElementedCase"}) {
    const std::string s(suffix);
    if (c.size() > s.size() && c.compare(c.size() - s.size(), s.size(), s) == 0) {
      c.resize(c.size() - s.size());
    }
  }
  std::string out;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const bool upper = std::isupper(static_cast<unsigned char>(c[i])) != 0;
    if (upper && i > 0) out += ' ';
    out +=
        i > 0 && upper ? static_cast<char>(std::tolower(static_cast<unsigned char>(c[i]))) : c[i];
  }
  return out;
}

// The door or window an element is a part of (through IfcRelAggregates, any depth), or null.
shared_ptr<IfcElement> fillingOf(const shared_ptr<IfcObjectDefinition>& object) {
  shared_ptr<IfcObjectDefinition> at = object;
  for (int depth = 0; depth < 16 && at; ++depth) {  // bounded: a cyclic file stops here
    shared_ptr<IfcObjectDefinition> up;
    for (const auto& rel : at->m_Decomposes_inverse) {
      if (auto r = rel.lock(); r && r->m_RelatingObject) up = r->m_RelatingObject;
    }
    if (!up) return nullptr;
    if (dynamic_pointer_cast<IfcDoor>(up) || dynamic_pointer_cast<IfcWindow>(up)) {
      return dynamic_pointer_cast<IfcElement>(up);
    }
    at = up;
  }
  return nullptr;
}

// The faces of a carve meshset as triangles through `transform` (IFC++'s placements), each
// wound as its face: carve's faces are polygons (a wall face around an opening has many
// corners), triangulated by ear clipping in their plane.
void appendMeshSet(const carve::mesh::MeshSet<3>& set, const carve::math::Matrix& transform,
                   double scale, TriangleMesh& out) {
  const int base = static_cast<int>(out.vertices.size());
  const auto* first = set.vertex_storage.data();
  for (const auto& v : set.vertex_storage) {
    const carve::geom::vector<3> p = transform * v.v;
    out.vertices.emplace_back(p.x * scale, p.y * scale, p.z * scale);
  }
  std::vector<carve::geom2d::P2> flat;
  std::vector<carve::triangulate::tri_idx> tris;
  std::vector<int> ring;
  for (const auto* m : set.meshes) {
    for (const auto* face : m->faces) {
      ring.clear();
      const auto* e = face->edge;
      for (std::size_t k = 0; k < face->n_edges; ++k, e = e->next) {
        ring.push_back(base + static_cast<int>(e->vert - first));
      }
      if (ring.size() < 3) continue;
      tris.clear();
      bool reversed = false;
      if (ring.size() == 3) {
        tris.emplace_back(0, 1, 2);
      } else {
        // Ear clipping wants the polygon counter-clockwise in its projection; a projection
        // that mirrors the face gives it clockwise: then the triangles come out wound
        // against the face and are turned back (zero-area ears between collinear points
        // keep the face's winding too, so every edge stays paired).
        face->getProjectedVertices(flat);
        reversed = carve::geom2d::signedArea(flat) < 0;
        if (reversed) std::reverse(flat.begin(), flat.end());
        carve::triangulate::triangulate(flat, tris);
        if (reversed) std::reverse(ring.begin(), ring.end());
      }
      for (const auto& t : tris) {
        if (reversed) {
          out.triangles.emplace_back(ring[t.a], ring[t.c], ring[t.b]);
        } else {
          out.triangles.emplace_back(ring[t.a], ring[t.b], ring[t.c]);
        }
      }
    }
  }
}

// The representations to mesh: the 'Body' ones, or every one but a bounding 'Box' when the
// product has no 'Body' (an author that leaves the identifier out).
std::vector<const RepresentationData*> bodies(const ProductShapeData& shape) {
  std::vector<const RepresentationData*> body, other;
  for (const auto& r : shape.m_vec_representations) {
    if (!r) continue;
    const std::string id = lower(utf8(r->m_representation_identifier));
    if (id == "body")
      body.push_back(r.get());
    else if (id != "box" && id != "axis" && id != "footprint")
      other.push_back(r.get());
  }
  return body.empty() ? other : body;
}

struct Part {
  TriangleMesh mesh;
  bool closed = true;  // every solid closed
};

// One meshset appended: its triangles checked closed on their own (two solids of one element
// may touch) and, closed with a negative volume (a mirroring placement), turned outward.
void appendSolid(const carve::mesh::MeshSet<3>& set, const carve::math::Matrix& transform,
                 double scale, Part& p) {
  TriangleMesh solid;
  appendMeshSet(set, transform, scale, solid);
  if (solid.triangles.empty()) return;
  const bool closed = checkEdges(welded(solid)).closed();
  if (closed && signedVolume(solid) < 0) {
    for (auto& t : solid.triangles) std::swap(t[1], t[2]);
  }
  p.closed = p.closed && closed;
  p.mesh.append(solid);
}

Part meshOf(ProductShapeData& shape, double scale) {
  Part p;
  const carve::math::Matrix transform = shape.getTransform();
  for (const auto* r : bodies(shape)) {
    for (const auto& item : r->m_vec_item_data) {
      if (!item) continue;
      for (const auto& set : item->m_meshsets) {
        if (set) appendSolid(*set, transform, scale, p);
      }
      for (const auto& set : item->m_meshsets_open) {
        if (!set || set->meshes.empty()) continue;
        appendSolid(*set, transform, scale, p);
        p.closed = false;
      }
    }
  }
  return p;
}

std::string nameOf(const IfcElement& e) {
  return e.m_Name ? utf8(e.m_Name->m_value) : std::string();
}

// The labels of the header: Name (+ kind), or the kind numbered; repeats numbered.
// Whether a Name already says what the element is: its kind's word, or for a slab the
// floor, roof or ceiling it is ("Floor of Lab", "South roof").
bool saysKind(const std::string& name, const std::string& kind) {
  const std::string n = lower(name);
  if (n.find(lower(kind)) != std::string::npos) return true;
  if (kind != "Slab") return false;
  for (const char* w : {"floor", "roof", "ceiling"}) {
    if (n.find(w) != std::string::npos) return true;
  }
  return false;
}

void nameElements(std::vector<IfcElementMesh>& elements, const std::vector<std::string>& names) {
  std::map<std::string, int> kindCount, nameCount, nameSeen;
  std::vector<std::string> label(elements.size());
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const std::string kind = elements[i].type.find("Furnish") != std::string::npos
                                 ? "Furniture"
                                 : kindOf(elements[i].type);
    const std::string& n = names[i];
    if (n.empty() || lower(n) == lower(kind)) {  // "Door": no name of its own
      label[i] = kind + " " + std::to_string(++kindCount[kind]);
      continue;
    }
    label[i] = saysKind(n, kind) ? n : n + " (" + kind + ")";
    ++nameCount[label[i]];
  }
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (nameCount.count(label[i]) && nameCount[label[i]] > 1) {
      label[i] += " " + std::to_string(++nameSeen[label[i]]);
    }
    elements[i].mesh.name = label[i];
  }
}

// An instance number given twice (ISO 10303-21 forbids it): IFC++ keeps one of the two, the
// other's users then hold an entity of the wrong type, and its converter dereferences the
// null that casts to (measured: a segfault in FaceConverter on a mutated IfcOpenHouse).
// Statements start after a ';' outside a 'string'.
Status firstRepeatedId(const std::string& path, const std::string& text) {
  std::unordered_set<unsigned long> ids;
  bool inString = false, atStart = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      inString = c != '\'';
      continue;
    }
    if (c == '\'') {
      inString = true, atStart = false;
    } else if (c == ';') {
      atStart = true;
    } else if (atStart && c == '#') {
      std::size_t j = i + 1;
      unsigned long id = 0;
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) {
        id = id * 10 + static_cast<unsigned long>(text[j++] - '0');
      }
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      if (j < text.size() && text[j] == '=' && !ids.insert(id).second) {
        return Error::format(path + ": holds instance #" + std::to_string(id) +
                             " twice (a broken IFC file)");
      }
      atStart = false;
    } else if (!std::isspace(static_cast<unsigned char>(c))) {
      atStart = false;
    }
  }
  return Status::success();
}

// A STEP file starts with ISO-10303-21; (after a byte-order mark or blanks) and ends with
// END-ISO-10303-21; (then blanks): IFC++ reads whatever lines a cut file holds, silently.
Status checkStep(const std::string& path, const std::string& text) {
  std::size_t at = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at]))) ++at;
  if (text.compare(at, 12, "ISO-10303-21") != 0) {
    return Error::format(path + ": is no IFC file (it does not start with ISO-10303-21;)");
  }
  std::size_t end = text.size();
  while (end > 0 && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  const std::string tail = "END-ISO-10303-21;";
  if (end < tail.size() || text.compare(end - tail.size(), tail.size(), tail) != 0) {
    return Error::format(path + ": is truncated (the IFC file does not end with " + tail + ")");
  }
  return firstRepeatedId(path, text);
}

struct Gathered {
  Part part;
  shared_ptr<IfcElement> element;  // the element or the door/window it is part of
  bool bodyless = true;            // had a body representation that gave no triangle
};

void gather(GeometryConverter& converter, double scale, IfcModel& out,
            std::vector<std::string>& noTriangles) {
  std::map<int, Gathered> byHost;  // entity id of the element (or its door/window) -> mesh
  for (auto& [id, shape] : converter.getShapeInputData()) {
    if (!shape) continue;
    const auto def = shape->m_ifc_object_definition.lock();
    const auto element = dynamic_pointer_cast<IfcElement>(def);
    if (!element || dynamic_pointer_cast<IfcFeatureElement>(def) ||
        dynamic_pointer_cast<IfcVirtualElement>(def)) {
      continue;
    }
    ++out.products;
    const auto filling = fillingOf(def);
    const auto host = filling ? filling : element;
    auto& g = byHost[host->m_entity_id];
    g.element = host;
    Part p = meshOf(*shape, scale);
    if (p.mesh.triangles.empty()) {
      if (!bodies(*shape).empty()) {
        noTriangles.push_back("#" + std::to_string(id) + " " + element->className());
      }
      continue;
    }
    g.part.closed = g.part.closed && p.closed;
    g.part.mesh.append(p.mesh);
  }
  std::vector<std::string> names;
  for (auto& [id, g] : byHost) {
    if (g.part.mesh.triangles.empty()) continue;
    IfcElementMesh e;
    e.mesh = std::move(g.part.mesh);
    e.type = g.element->className();
    e.entityId = id;
    if (g.element->m_GlobalId) e.globalId = utf8(g.element->m_GlobalId->m_value);
    e.closed = g.part.closed;
    e.openings = g.element->m_HasOpenings_inverse.size();
    names.push_back(nameOf(*g.element));
    out.elements.push_back(std::move(e));
  }
  nameElements(out.elements, names);
}

std::string listed(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size() && i < 5; ++i) s += (i ? ", " : "") + items[i];
  if (items.size() > 5) s += ", ...";
  return s;
}

void warn(const Messages& messages, const std::vector<std::string>& noTriangles, IfcModel& out) {
  if (!noTriangles.empty()) {
    out.warnings.push_back("IFC++ gave no triangle for " + std::to_string(noTriangles.size()) +
                           " element(s) with a body (" + listed(noTriangles) + ")");
  }
  std::vector<std::string> open;
  for (const auto& e : out.elements) {
    if (!e.closed) open.push_back(e.mesh.name);
  }
  if (!open.empty()) {
    out.warnings.push_back(std::to_string(open.size()) + " of " +
                           std::to_string(out.elements.size()) +
                           " elements are not closed solids (" + listed(open) +
                           "): their faces are kept as IFC++ gives them");
  }
  for (const auto& m : messages.texts) out.warnings.push_back("IFC++: " + m);
  if (messages.more > 0) {
    out.warnings.push_back("IFC++ reported " + std::to_string(messages.more) + " more messages");
  }
}

// IFC++'s RepresentationConverter::subtractOpenings reads an opening's placement before it
// checks it is there: an opening without one (optional in IFC, or a reference of the wrong
// type, which IFC++ reads as none) would crash it. Such openings are taken off the elements
// they void (not cut, warned); returns their numbers.
std::vector<std::string> dropUnplacedOpenings(BuildingModel& model) {
  std::vector<std::string> dropped;
  for (const auto& [id, entity] : model.getMapIfcEntities()) {
    const auto element = dynamic_pointer_cast<IfcElement>(entity);
    if (!element) continue;
    auto& voids = element->m_HasOpenings_inverse;
    voids.erase(std::remove_if(voids.begin(), voids.end(),
                               [&](const weak_ptr<IfcRelVoidsElement>& v) {
                                 const auto rel = v.lock();
                                 const auto opening = rel ? rel->m_RelatedOpeningElement : nullptr;
                                 if (!opening || opening->m_ObjectPlacement) return false;
                                 dropped.push_back("#" + std::to_string(opening->m_entity_id));
                                 return true;
                               }),
                voids.end());
  }
  return dropped;
}

// Parses and meshes; IFC++'s and carve's exceptions are caught by the caller.
Result<IfcModel> convert(const std::string& path, std::string& text, double scale) {
  Messages messages;
  IfcModel out;
  const Utf8Ctype utf8Ctype;
  auto model = std::make_shared<BuildingModel>();
  auto reader = std::make_shared<ReaderSTEP>();
  reader->setMessageCallBack(&messages, &Messages::receive);
  model->setMessageCallBack(&messages, &Messages::receive);
  reader->loadModelFromString(text, model);
  if (model->getMapIfcEntities().empty()) {
    return Error::format(path + ": IFC++ read no IFC entity from it" +
                         (messages.texts.empty() ? "" : " (" + messages.texts.front() + ")"));
  }
  const auto unplaced = dropUnplacedOpenings(*model);
  GeometryConverter converter(model);
  converter.setMessageCallBack(&messages, &Messages::receive);
  converter.convertGeometry();
  if (model->getUnitConverter()) {
    out.metresPerUnit = model->getUnitConverter()->getLengthInMeterFactor();
  }
  std::vector<std::string> noTriangles;
  gather(converter, scale, out, noTriangles);
  if (out.elements.empty()) {
    return Error::invalid(path + ": holds no element geometry (" + std::to_string(out.products) +
                          " building elements, none with a body IFC++ could mesh)");
  }
  warn(messages, noTriangles, out);
  if (!unplaced.empty()) {
    out.warnings.insert(out.warnings.begin(), std::to_string(unplaced.size()) +
                                                  " opening(s) without a placement are not cut (" +
                                                  listed(unplaced) + ")");
  }
  return out;
}

}  // namespace

Result<IfcModel> readIfc(const std::string& path, double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) return Error::invalid("the model scale must be > 0");
  auto text = readTextFile(path);
  if (!text) return text.error();
  if (auto st = checkStep(path, *text); !st) return st.error();
  try {
    return convert(path, *text, scale);
  } catch (const carve::exception& e) {
    return Error::format(path + ": IFC++ could not mesh it (carve: " + e.str() + ")");
  } catch (const std::exception& e) {
    return Error::format(path + ": IFC++ could not read it (" + std::string(e.what()) + ")");
  } catch (...) {
    return Error::format(path + ": IFC++ could not read it (an unknown exception)");
  }
}

Result<std::vector<TriangleMesh>> readIfcModel(const std::string& path, double scale) {
  auto model = readIfc(path, scale);
  if (!model) return model.error();
  std::vector<TriangleMesh> out;
  out.reserve(model->elements.size());
  for (auto& e : model->elements) out.push_back(std::move(e.mesh));
  return out;
}

}  // namespace traverse::mesh
