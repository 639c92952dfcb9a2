#include "world_sim/scene/sdf_world_loader.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <tinyxml2.h>

#include "world_sim/scene/mesh_file_loader.h"
#include "world_sim/scene/primitives.h"

namespace murmur::scene {
namespace fs = std::filesystem;
namespace {

// Paths come from the world file: a name too long or a loop must be "not found", not a
// filesystem_error escaping the loader (found by fuzzing).
bool isDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}
bool isRegularFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

constexpr int kMaxIncludeDepth = 16;
constexpr double kGroundMarginM = 1.0;  // a built-in ground reaches this far beyond the other models

/// Standard Gazebo models, used when no model path holds a folder of that name (as in a Gazebo
/// install's share/models). A light has no <model>: nothing is drawn.
struct BuiltinModel {
  const char* name;
  const char* sdf;
  bool ground;  // clipped to the other models' footprint
};
constexpr BuiltinModel kBuiltinModels[] = {
    {"ground_plane",
     "<sdf version='1.6'><model name='ground_plane'><static>true</static><link name='link'><visual name='visual'>"
     "<geometry><plane><normal>0 0 1</normal><size>100 100</size></plane></geometry></visual></link></model></sdf>",
     true},
    {"asphalt_plane",
     "<sdf version='1.6'><model name='asphalt_plane'><static>true</static><link name='link'><visual name='visual'>"
     "<geometry><box><size>200 200 0.1</size></box></geometry></visual></link></model></sdf>",
     true},
    {"sun", "<sdf version='1.6'><light type='directional' name='sun'/></sdf>", false},
};

std::vector<double> parseNumbers(const char* text) {
  std::vector<double> out;
  if (text == nullptr) return out;
  std::istringstream in(text);
  double value = 0.0;
  while (in >> value) out.push_back(value);
  return out;
}

const char* childText(const tinyxml2::XMLElement& e, const char* name) {
  const tinyxml2::XMLElement* c = e.FirstChildElement(name);
  return c != nullptr ? c->GetText() : nullptr;
}

std::string trimmed(const char* text) {
  if (text == nullptr) return {};
  std::string s(text);
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

/// Loader state for one load() call: where we are (for error messages) and a mesh cache.
class Parser {
 public:
  explicit Parser(std::vector<std::string> model_paths) : model_paths_(std::move(model_paths)) {}

  void loadFile(const fs::path& path, World& world);
  /// The built-in model a model://NAME uri stands for, if no model path has NAME.
  const BuiltinModel* builtin(const std::string& uri) const;
  std::vector<std::string> takeWarnings() { return std::move(warnings_); }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw WorldLoadError("model '" + model_ + "' in " + file_.string() + ": " + what);
  }
  Eigen::Isometry3d pose(const tinyxml2::XMLElement& e);
  Eigen::Vector3d vector3(const char* text, const Eigen::Vector3d& fallback, const char* what) const;
  double scalar(const tinyxml2::XMLElement& e, const char* name, double fallback) const;
  fs::path resolveUri(const std::string& uri) const;
  fs::path resolveModelDir(const std::string& uri) const;
  const TriangleMesh& mesh(const fs::path& path);
  void addModel(const tinyxml2::XMLElement& model, const Eigen::Isometry3d& T_W_P, TriangleMesh& out, int depth);
  /// False when the include holds no model (a light).
  bool addInclude(const tinyxml2::XMLElement& include, const Eigen::Isometry3d& T_W_P, TriangleMesh& out,
                  ModelPlacement* placement, int depth);
  void clipGround(ModelPlacement& placement, TriangleMesh& triangles_W, const Eigen::AlignedBox3d& others_W);
  void addVisual(const tinyxml2::XMLElement& visual, const Eigen::Isometry3d& T_W_V, TriangleMesh& out);
  const tinyxml2::XMLElement* openModelFile(const fs::path& sdf, tinyxml2::XMLDocument& doc) const;

  std::vector<std::string> model_paths_;
  fs::path file_;      // SDF file being parsed
  std::string model_;  // model being parsed
  std::map<fs::path, TriangleMesh> meshes_;
  std::vector<std::string> warnings_;
};

/// The SDF file of a model folder: model.config's <sdf> entry (as Gazebo reads it), else model.sdf.
fs::path modelFileIn(const fs::path& dir) {
  tinyxml2::XMLDocument config;
  if (config.LoadFile((dir / "model.config").string().c_str()) == tinyxml2::XML_SUCCESS) {
    const tinyxml2::XMLElement* model = config.FirstChildElement("model");
    const tinyxml2::XMLElement* sdf = model != nullptr ? model->FirstChildElement("sdf") : nullptr;
    const std::string name = sdf != nullptr ? trimmed(sdf->GetText()) : std::string();
    if (!name.empty() && isRegularFile(dir / name)) return dir / name;
  }
  return dir / "model.sdf";
}

Eigen::Isometry3d Parser::pose(const tinyxml2::XMLElement& e) {
  const tinyxml2::XMLElement* p = e.FirstChildElement("pose");
  if (p == nullptr) return Eigen::Isometry3d::Identity();
  const std::string frame = trimmed(p->Attribute("relative_to"));
  if (!frame.empty() || !trimmed(p->Attribute("frame")).empty()) {
    warnings_.push_back("model '" + model_ + "' in " + file_.string() + ": pose frame '" + frame +
                        trimmed(p->Attribute("frame")) + "' ignored, pose taken relative to its parent");
  }
  const std::vector<double> v = parseNumbers(p->GetText());
  if (v.size() != 6 && !v.empty()) fail("<pose> needs 6 numbers, got '" + trimmed(p->GetText()) + "'");
  if (v.empty()) return Eigen::Isometry3d::Identity();
  const double k = p->BoolAttribute("degrees", false) ? M_PI / 180.0 : 1.0;
  return poseFromXyzRpy(v[0], v[1], v[2], k * v[3], k * v[4], k * v[5]);
}

Eigen::Vector3d Parser::vector3(const char* text, const Eigen::Vector3d& fallback, const char* what) const {
  if (text == nullptr) return fallback;
  const std::vector<double> v = parseNumbers(text);
  if (v.size() != 3) fail(std::string("<") + what + "> needs 3 numbers, got '" + trimmed(text) + "'");
  return {v[0], v[1], v[2]};
}

double Parser::scalar(const tinyxml2::XMLElement& e, const char* name, double fallback) const {
  const char* text = childText(e, name);
  if (text == nullptr) return fallback;
  const std::vector<double> v = parseNumbers(text);
  if (v.size() != 1) fail(std::string("<") + name + "> needs 1 number, got '" + trimmed(text) + "'");
  return v[0];
}

fs::path Parser::resolveModelDir(const std::string& uri) const {
  // model://NAME[/rest]: NAME is a folder in one of the model paths.
  const std::string rest = uri.substr(8);
  const std::string name = rest.substr(0, rest.find('/'));
  const std::string tail = rest.size() > name.size() ? rest.substr(name.size() + 1) : std::string();
  for (const std::string& dir : model_paths_) {
    const fs::path candidate = fs::path(dir) / name;
    if (isDirectory(candidate)) return tail.empty() ? candidate : candidate / tail;
  }
  fail("cannot resolve " + uri + " (model '" + name + "' not found in the model paths)");
}

const BuiltinModel* Parser::builtin(const std::string& uri) const {
  if (uri.rfind("model://", 0) != 0) return nullptr;
  std::string name = uri.substr(8);
  while (!name.empty() && name.back() == '/') name.pop_back();
  for (const std::string& dir : model_paths_) {
    if (isDirectory(fs::path(dir) / name)) return nullptr;
  }
  for (const BuiltinModel& m : kBuiltinModels) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

fs::path Parser::resolveUri(const std::string& uri) const {
  if (uri.rfind("model://", 0) == 0) return resolveModelDir(uri);
  std::string path = uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri;
  const fs::path p(path);
  return p.is_absolute() ? p : file_.parent_path() / p;
}

const TriangleMesh& Parser::mesh(const fs::path& path) {
  auto it = meshes_.find(path);
  if (it != meshes_.end()) return it->second;
  try {
    return meshes_.emplace(path, loadMeshFile(path.string())).first->second;
  } catch (const WorldLoadError& e) {
    fail(e.what());
  }
}

void Parser::addVisual(const tinyxml2::XMLElement& visual, const Eigen::Isometry3d& T_W_V, TriangleMesh& out) {
  const tinyxml2::XMLElement* geometry = visual.FirstChildElement("geometry");
  if (geometry == nullptr) return;
  if (const auto* m = geometry->FirstChildElement("mesh")) {
    const std::string uri = trimmed(childText(*m, "uri"));
    if (uri.empty()) fail("<mesh> without <uri>");
    TriangleMesh part = mesh(resolveUri(uri));
    part.transform(T_W_V, vector3(childText(*m, "scale"), Eigen::Vector3d::Ones(), "scale"));
    out.append(part);
  } else if (const auto* b = geometry->FirstChildElement("box")) {
    TriangleMesh part = makeBox(vector3(childText(*b, "size"), Eigen::Vector3d::Ones(), "size"));
    out.append(part, T_W_V);
  } else if (const auto* c = geometry->FirstChildElement("cylinder")) {
    out.append(makeCylinder(scalar(*c, "radius", 0.5), scalar(*c, "length", 1.0)), T_W_V);
  } else if (const auto* s = geometry->FirstChildElement("sphere")) {
    out.append(makeSphere(scalar(*s, "radius", 0.5)), T_W_V);
  } else if (const auto* p = geometry->FirstChildElement("plane")) {
    const std::vector<double> size = parseNumbers(childText(*p, "size"));
    const Eigen::Vector2d size_m = size.size() == 2 ? Eigen::Vector2d(size[0], size[1]) : Eigen::Vector2d(1.0, 1.0);
    out.append(makePlane(vector3(childText(*p, "normal"), Eigen::Vector3d::UnitZ(), "normal"), size_m), T_W_V);
  } else if (const auto* other = geometry->FirstChildElement()) {
    warnings_.push_back("model '" + model_ + "' in " + file_.string() + ": <" + other->Name() +
                        "> geometry is not supported, visual '" + trimmed(visual.Attribute("name")) + "' skipped");
  }
}

void Parser::addModel(const tinyxml2::XMLElement& model, const Eigen::Isometry3d& T_W_P, TriangleMesh& out,
                      int depth) {
  const std::string saved_model = model_;
  if (const char* name = model.Attribute("name")) model_ = name;
  const Eigen::Isometry3d T_W_M = T_W_P * pose(model);
  for (const auto* link = model.FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    const Eigen::Isometry3d T_W_L = T_W_M * pose(*link);
    for (const auto* v = link->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual")) {
      addVisual(*v, T_W_L * pose(*v), out);
    }
  }
  for (const auto* m = model.FirstChildElement("model"); m; m = m->NextSiblingElement("model")) {
    addModel(*m, T_W_M, out, depth + 1);
  }
  for (const auto* i = model.FirstChildElement("include"); i; i = i->NextSiblingElement("include")) {
    addInclude(*i, T_W_M, out, nullptr, depth + 1);
  }
  model_ = saved_model;
}

const tinyxml2::XMLElement* Parser::openModelFile(const fs::path& sdf, tinyxml2::XMLDocument& doc) const {
  if (doc.LoadFile(sdf.string().c_str()) != tinyxml2::XML_SUCCESS) {
    throw WorldLoadError("model '" + model_ + "': cannot parse " + sdf.string() + ": " + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.FirstChildElement("sdf");
  const tinyxml2::XMLElement* model = root != nullptr ? root->FirstChildElement("model") : nullptr;
  if (model == nullptr) throw WorldLoadError("model '" + model_ + "': no <sdf><model> in " + sdf.string());
  return model;
}

bool Parser::addInclude(const tinyxml2::XMLElement& include, const Eigen::Isometry3d& T_W_P, TriangleMesh& out,
                        ModelPlacement* placement, int depth) {
  if (depth > kMaxIncludeDepth) fail("includes nested deeper than " + std::to_string(kMaxIncludeDepth));
  const std::string uri = trimmed(childText(include, "uri"));
  if (uri.empty()) fail("<include> without <uri>");
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* model = nullptr;
  fs::path sdf;
  if (const BuiltinModel* b = builtin(uri)) {
    doc.Parse(b->sdf);
    model = doc.FirstChildElement("sdf")->FirstChildElement("model");
    if (model == nullptr) return false;
    sdf = uri;
  } else {
    sdf = resolveUri(uri);
    if (isDirectory(sdf)) sdf = modelFileIn(sdf);
    if (!isRegularFile(sdf)) fail("model file not found: " + sdf.string() + " (from " + uri + ")");
    model = openModelFile(sdf, doc);
  }
  // The include's <pose> replaces the included model's own pose, as in Gazebo.
  const Eigen::Isometry3d T_W_M =
      include.FirstChildElement("pose") != nullptr ? T_W_P * pose(include) : T_W_P * pose(*model);
  if (placement != nullptr) {
    const std::string name = trimmed(childText(include, "name"));
    placement->name = !name.empty() ? name : trimmed(model->Attribute("name"));
    placement->source = uri;
    placement->T_W_M = T_W_M;
    const std::string is_static = trimmed(childText(include, "static"));
    const std::string model_static = trimmed(childText(*model, "static"));
    placement->is_static = !is_static.empty() ? (is_static == "1" || is_static == "true")
                                              : (model_static == "1" || model_static == "true");
  }
  const fs::path saved_file = file_;
  const std::string saved_model = model_;
  file_ = sdf;
  // Compose from the include frame: clear the model's own pose by parsing links directly.
  tinyxml2::XMLDocument copy;
  tinyxml2::XMLElement* clone = model->DeepClone(&copy)->ToElement();
  copy.InsertEndChild(clone);
  if (tinyxml2::XMLElement* own_pose = clone->FirstChildElement("pose")) clone->DeleteChild(own_pose);
  addModel(*clone, T_W_M, out, depth);
  file_ = saved_file;
  model_ = saved_model;
  return true;
}

/// A built-in ground as large as Gazebo's would make the world's box (and every grid over it)
/// huge: it is cut to the other models' footprint plus kGroundMarginM, if it lies flat.
void Parser::clipGround(ModelPlacement& placement, TriangleMesh& triangles_W, const Eigen::AlignedBox3d& others_W) {
  const Eigen::AlignedBox3d own = triangles_W.bounds();
  if (others_W.isEmpty() || own.isEmpty() || std::abs(placement.T_W_M.linear()(2, 2) - 1.0) > 1e-9) return;
  Eigen::AlignedBox2d cut(others_W.min().head<2>().array() - kGroundMarginM, others_W.max().head<2>().array() + kGroundMarginM);
  cut = cut.intersection(Eigen::AlignedBox2d(own.min().head<2>(), own.max().head<2>()));
  if (cut.isEmpty()) return;
  const Eigen::Vector3d lo(cut.min().x(), cut.min().y(), own.min().z()), hi(cut.max().x(), cut.max().y(), own.max().z());
  if (own.sizes().z() > 0.0) {
    triangles_W = makeBoxBetween(lo, hi);
  } else {
    triangles_W = makePlane(Eigen::Vector3d::UnitZ(), cut.sizes());
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = 0.5 * (lo + hi);
    triangles_W.transform(T);
  }
  std::ostringstream note;
  note << "model '" << placement.name << "': built-in " << placement.source << " cut to x [" << lo.x() << ", " << hi.x()
       << "], y [" << lo.y() << ", " << hi.y() << "] (the other models plus " << kGroundMarginM << " m)";
  warnings_.push_back(note.str());
}

void Parser::loadFile(const fs::path& path, World& world) {
  file_ = path;
  model_ = "(world)";
  tinyxml2::XMLDocument doc;
  if (!isRegularFile(path)) throw WorldLoadError("world file not found: " + path.string());
  if (doc.LoadFile(path.string().c_str()) != tinyxml2::XML_SUCCESS) {
    throw WorldLoadError("cannot parse world file " + path.string() + ": " + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* sdf = doc.FirstChildElement("sdf");
  if (sdf == nullptr) throw WorldLoadError("no <sdf> root element in " + path.string());
  // A world, or a model file loaded on its own as a one-model world.
  const tinyxml2::XMLElement* parent = sdf->FirstChildElement("world");
  if (parent == nullptr) parent = sdf;
  struct Part {
    ModelPlacement placement;
    TriangleMesh triangles_W;
    bool ground = false;
  };
  std::vector<Part> parts;
  for (const auto* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag != "model" && tag != "include") continue;
    Part part;
    ModelPlacement& placement = part.placement;
    if (tag == "model") {
      placement.name = trimmed(e->Attribute("name"));
      placement.T_W_M = pose(*e);
      const std::string s = trimmed(childText(*e, "static"));
      placement.is_static = s == "1" || s == "true";
      const auto* inner = e->FirstChildElement("include");
      placement.source = inner != nullptr ? trimmed(childText(*inner, "uri")) : "inline";
      addModel(*e, Eigen::Isometry3d::Identity(), part.triangles_W, 0);
    } else {
      const BuiltinModel* b = builtin(trimmed(childText(*e, "uri")));
      part.ground = b != nullptr && b->ground;
      if (!addInclude(*e, Eigen::Isometry3d::Identity(), part.triangles_W, &placement, 0)) continue;
    }
    parts.push_back(std::move(part));
  }
  Eigen::AlignedBox3d others_W;
  for (const Part& part : parts) {
    if (!part.ground) others_W.extend(part.triangles_W.bounds());
  }
  for (Part& part : parts) {
    if (part.ground) clipGround(part.placement, part.triangles_W, others_W);
    world.addModel(std::move(part.placement), part.triangles_W);
  }
  if (world.models.empty()) throw WorldLoadError("no <model> or <include> in " + path.string());
}

}  // namespace

Eigen::Isometry3d poseFromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

void SdfWorldLoader::Config::validate(murmur::config::Issues& issues) const {
  for (const std::string& dir : model_paths) issues.check(!dir.empty(), "model_paths", "entries must not be empty");
}

World SdfWorldLoader::load(const std::string& world_path) const {
  const fs::path path(world_path);
  std::vector<std::string> paths = config_.model_paths;
  paths.push_back(path.parent_path().string());
  paths.push_back((path.parent_path() / ".." / "models").lexically_normal().string());
  Parser parser(paths);
  World world;
  parser.loadFile(path, world);
  world.warnings = parser.takeWarnings();
  return world;
}

}  // namespace murmur::scene
