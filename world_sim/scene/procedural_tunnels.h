#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "world_sim/scene/world.h"

namespace murmur::scene {

/// A junction or a dead end of the network: a round shaft of radius_m joining its tunnels.
struct TunnelNode {
  Eigen::Vector3d floor_W = Eigen::Vector3d::Zero();  ///< floor centre
  double radius_m = 0.0;
  double height_m = 0.0;
};

/// A tunnel between two nodes: flat floor for flat_start_m / flat_end_m beyond each node, a
/// straight ramp between (frame W, metres; the floor is flat across, the ceiling height_m above it).
struct TunnelSegment {
  int from = 0, to = 0;  ///< indices into TunnelNetwork::nodes
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero(), end_W = Eigen::Vector3d::Zero();  ///< floor centres of the nodes
  double width_m = 0.0;   ///< wall to wall, before roughness
  double height_m = 0.0;  ///< floor to ceiling, before roughness
  double flat_start_m = 0.0, flat_end_m = 0.0;
  bool open_ceiling = false;  ///< its ceiling opens into a stope (TunnelNetwork::stopes): no ceiling triangles there
  bool dead_end = false;      ///< `to` is a dead end

  /// Horizontal length between the node centres.
  double horizontalLengthM() const { return (end_W - start_W).head<2>().norm(); }
  /// Floor height at horizontal distance s_m from start_W (clamped to the segment).
  double floorZ(double s_m) const;
  /// Slope of the ramp, degrees (0 when flat).
  double slopeDeg() const;
  /// Length of the floor's centreline, ramp included.
  double centrelineLengthM() const;
};

/// A large room at a node: a box with rounded edges, floor at floor_centre_W.z().
struct TunnelChamber {
  int node = 0;
  Eigen::Vector3d floor_centre_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< x, y, height before roughness
  /// The chamber's box (before roughness), frame W.
  Eigen::AlignedBox3d box() const {
    const Eigen::Vector3d half(0.5 * size_m.x(), 0.5 * size_m.y(), 0.0);
    return {floor_centre_W - half, floor_centre_W + half + Eigen::Vector3d(0.0, 0.0, size_m.z())};
  }
};

/// The void above an open ceiling: the tunnel's walls carried straight up from half its height
/// to a cap, between two square ends across the tunnel (frame W, metres along the segment's
/// horizontal axis from its start_W).
struct TunnelStope {
  int segment = 0;        ///< index into TunnelNetwork::segments
  double from_m = 0.0;    ///< start of the opening along the segment
  double to_m = 0.0;      ///< its end
  double cap_z_m = 0.0;   ///< height of the cap in W, before roughness
};

/// The generated network: nodes joined by segments, chambers at some nodes, stopes over the open ceilings.
struct TunnelNetwork {
  std::vector<TunnelNode> nodes;
  std::vector<TunnelSegment> segments;
  std::vector<TunnelChamber> chambers;
  std::vector<TunnelStope> stopes;  ///< one per segment with open_ceiling
  int start_chamber = 0;  ///< index into chambers

  /// Sum of the segments' centreline lengths.
  double centrelineLengthM() const;
};

/// Seeded, deterministic mine: tunnels on a jittered grid of junctions (a random spanning tree
/// plus a share of the remaining grid edges, so there are loops), dead-end spurs, ramps, a few
/// chambers (one is the start chamber), some tunnels whose ceiling opens into a stope rising beyond
/// the camera's range. The surface is one closed skin around the air (rock outside carries no
/// triangles), extracted from a signed distance field with surface nets, with value-noise
/// roughness on walls and ceilings (floors stay flat across). Frame W: z up, floors between 0 and
/// elevation_range_m. The same Config gives byte-identical triangles on every platform (own RNG,
/// no std distributions).
class ProceduralTunnels {
 public:
  struct Config {
    std::uint64_t seed = 1;            ///< the same seed gives the same network
    int nodes_x = 7;                   ///< junction grid along x
    int nodes_y = 7;                   ///< junction grid along y
    double node_spacing_m = 16.0;      ///< grid pitch
    double node_jitter_m = 2.5;        ///< junctions move up to this far in x and y
    double loop_fraction = 0.6;        ///< share of the grid edges outside the spanning tree that are dug
    int dead_ends = 8;                 ///< spurs that end blind (fewer if they do not fit)
    double dead_end_length_min_m = 5.0;  ///< length of a spur, drawn per spur in [min, max]
    double dead_end_length_max_m = 8.0;  ///< upper end of the spurs' length range
    double width_min_m = 2.4;          ///< drawn per tunnel; roughness adds up to +-roughness_m per wall
    double width_max_m = 3.6;          ///< upper end of the tunnels' width range
    double height_min_m = 2.8;         ///< floor to ceiling, drawn per tunnel in [min, max]
    double height_max_m = 3.7;         ///< upper end of the tunnels' height range
    double max_slope_deg = 15.0;       ///< steepest ramp
    double elevation_range_m = 4.0;    ///< floors of junctions lie in [0, this]
    int chambers = 3;                  ///< including the start chamber
    Eigen::Vector3d chamber_size_min_m{8.0, 8.0, 4.5};   ///< a chamber's x, y, height, drawn in [min, max]
    Eigen::Vector3d chamber_size_max_m{12.0, 12.0, 5.5};  ///< upper end of the chambers' size range
    double open_ceiling_fraction = 0.05;  ///< share of the tunnels whose ceiling opens into a stope (the lowest first)
    double stope_clear_height_m = 10.5;   ///< floor to cap under an opening; above the camera's max_range_m (10 m)
    double roughness_m = 0.15;         ///< amplitude of the wall and ceiling noise
    double roughness_wavelength_m = 2.0;  ///< scale of that noise along the walls
    double mesh_cell_m = 0.5;          ///< sampling of the distance field (triangles are about this size)

    template <class V>
    void visitFields(V& v) {
      v("seed", seed); v("nodes_x", nodes_x); v("nodes_y", nodes_y); v("node_spacing_m", node_spacing_m);
      v("node_jitter_m", node_jitter_m); v("loop_fraction", loop_fraction); v("dead_ends", dead_ends);
      v("dead_end_length_min_m", dead_end_length_min_m); v("dead_end_length_max_m", dead_end_length_max_m);
      v("width_min_m", width_min_m); v("width_max_m", width_max_m); v("height_min_m", height_min_m);
      v("height_max_m", height_max_m); v("max_slope_deg", max_slope_deg); v("elevation_range_m", elevation_range_m);
      v("chambers", chambers); v("chamber_size_min_m", chamber_size_min_m); v("chamber_size_max_m", chamber_size_max_m);
      v("open_ceiling_fraction", open_ceiling_fraction); v("stope_clear_height_m", stope_clear_height_m); v("roughness_m", roughness_m);
      v("roughness_wavelength_m", roughness_wavelength_m); v("mesh_cell_m", mesh_cell_m);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// The default mine (7 x 7 junctions, about 1.1 km of tunnels).
  ProceduralTunnels() : config_() {}
  /// A mine from explicit parameters (validate() them first).
  explicit ProceduralTunnels(Config config) : config_(std::move(config)) {}

  /// Builds the world (start region: the start chamber's floor). Deterministic in config.
  World generate() const;
  /// The network generate() digs.
  TunnelNetwork network() const;

 private:
  Config config_;
};

}  // namespace murmur::scene
