#include "deploy/map_safety/report_json.h"

#include <Eigen/Eigenvalues>

namespace murmur::map_safety {
namespace {

nlohmann::json point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
nlohmann::json point(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::json counts(const SafetyCounts& c) {
  return {{"cells_counted", c.counted},
          {"free_cells", c.free},
          {"free_cells_in_a_surface", c.free_in_surface},
          {"free_cells_in_a_solid", c.free_in_solid},
          {"safe_cells", c.safe},
          {"colliding_safe_cells", c.colliding_safe},
          {"colliding_safe_cells_in_a_solid", c.colliding_safe_in_solid},
          {"unknown_cells", c.unknown},
          {"unknown_cells_open", c.unknown_open}};
}

nlohmann::json box(const BoxReport& b, bool at_point, int list) {
  nlohmann::json j = counts(b.counts);
  j["centre_m"] = point(b.centre_W);
  j["components_traced"] = b.traced.components;
  j["beams"] = b.traced.beams;
  if (at_point) {
    const std::optional<double>& believed = b.centre.believed_clearance_m;
    j["safe_set_clearance_m"] = believed ? nlohmann::json(*believed) : nlohmann::json(nullptr);
    j["true_clearance_m"] = b.centre.true_clearance_m;
    j["in_a_solid"] = b.centre.in_solid;
  }
  if (list > 0) {
    nlohmann::json cells = nlohmann::json::array();
    for (const CollidingCell& c : b.listed)
      cells.push_back({{"cell_m", point(c.centre_W)},
                       {"p", c.p},
                       {"safe_set_clearance_m", c.believed_clearance_m},
                       {"true_clearance_m", c.true_clearance_m},
                       {"in_a_solid", c.in_solid}});
    j["colliding_safe_cells_listed"] = cells;
  }
  return j;
}

nlohmann::json blame(const BlameReport& report) {
  nlohmann::json list = nlohmann::json::array();
  for (const CellBlame& b : report.components) {
    const mapping::GaussianComponent& c = b.component;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(c.covariance, Eigen::EigenvaluesOnly);
    const Eigen::Vector3f sd = eig.eigenvalues().cwiseMax(0.0F).cwiseSqrt();
    list.push_back({{"robot", c.id.robot()},
                    {"id", c.id.value},
                    {"in_range", c.in_range},
                    {"support", c.support},
                    {"misses", b.misses},
                    {"hits", b.hits},
                    {"origin_m", point(c.origin_W)},
                    {"mean_m", point(c.mean_W)},
                    {"sigma_m", point(sd)}});
  }
  return {{"cell_at_m", point(report.p_W)}, {"components", list}};
}

nlohmann::json world(const MeshSolids& solids) {
  return {{"open_edges", solids.openEdges()},
          {"net_area_fraction", solids.netAreaFraction()},
          {"signed_volume_m3", solids.signedVolume_m3()},
          {"solid_outside", solids.solidOutside()}};
}

}  // namespace

nlohmann::json reportJson(const Report& report, const MapSafety& safety, std::size_t components_left_out, int list) {
  nlohmann::json boxes = nlohmann::json::array();
  for (std::size_t b = 0; b < report.boxes.size(); ++b) boxes.push_back(box(report.boxes[b], b < report.at_boxes, list));
  nlohmann::json blames = nlohmann::json::array();
  for (const BlameReport& b : report.blames) blames.push_back(blame(b));
  return {{"components", report.components},
          {"components_left_out", components_left_out},
          {"body_radius_m", safety.config().body.radius_m},
          {"collision_radius_m", safety.config().safe.collision_radius_m},
          {"world", world(safety.solids())},
          {"blame", blames},
          {"boxes", boxes},
          {"total", counts(report.total)}};
}

}  // namespace murmur::map_safety
