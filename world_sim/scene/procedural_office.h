#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/config/config_issues.h"
#include "world_sim/scene/world.h"

namespace murmur::scene {

/// A door opening of the generated office: full height up to height_m, lintel above (frame W).
struct OfficeDoor {
  Eigen::Vector2d centre_W;  ///< centre of the opening on the wall's mid-plane, xy
  int cross_axis = 1;        ///< axis one walks along to pass it (0: x, the wall runs along y; 1: y)
  double width_m = 0.0;
  double height_m = 0.0;
  int room_a = -1;  ///< index into OfficePlan::rooms
  int room_b = -1;  ///< the room on the other side, -1 for a corridor
};

/// A room: its clear floor rectangle (inside faces of its walls) and the doors into it.
struct OfficeRoom {
  Eigen::AlignedBox2d clear_W;
  std::vector<int> doors;  ///< indices into OfficePlan::doors
};

/// The layout of a generated office floor, frame W (xy, metres).
struct OfficePlan {
  Eigen::AlignedBox2d hall_W;                   ///< entrance hall, clear
  std::vector<Eigen::AlignedBox2d> corridors_W;  ///< corridors, clear (walls outside the boxes)
  std::vector<OfficeRoom> rooms;
  std::vector<OfficeDoor> doors;
};

/// Seeded, deterministic office floor. Frame W: origin at the floor centre, z up, floor top at
/// z = 0, ceiling at ceiling_height_m; a closed building (floor and ceiling slabs, exterior walls).
/// An entrance hall spans the -x end; two corridors run along x from it, joined by cross
/// corridors; rooms line the corridors, each with a door to its corridor and some with a door
/// to a neighbour; furniture stands in the rooms and leaves every door reachable. The same
/// Config gives byte-identical triangles on every platform (own RNG, no std distributions).
class ProceduralOffice {
 public:
  struct Config {
    std::uint64_t seed = 1;              ///< the same seed gives the same floor plan
    Eigen::Vector2d size_m{40.0, 30.0};  ///< outer footprint x, y
    double ceiling_height_m = 2.7;       ///< floor top to ceiling underside
    double wall_thickness_m = 0.12;      ///< every wall, exterior included
    double slab_thickness_m = 0.2;       ///< floor and ceiling slabs
    double hall_depth_m = 6.0;           ///< entrance hall along x
    double corridor_width_min_m = 1.6;   ///< clear width between corridor walls, drawn per corridor
    double corridor_width_max_m = 2.2;   ///< upper end of the corridors' width range
    int cross_corridors = 1;             ///< corridors along y joining the two main corridors
    double room_width_min_m = 3.0;       ///< room size along its corridor
    double room_width_max_m = 5.5;       ///< upper end of the rooms' size range
    double middle_row_depth_min_m = 3.8;  ///< depth of each of the two rows between the corridors
    double middle_row_depth_max_m = 4.8;  ///< upper end of that depth's range
    double door_width_min_m = 0.9;       ///< clear opening, drawn per door
    double door_width_max_m = 1.2;       ///< upper end of the doors' width range
    double door_height_m = 2.05;         ///< floor to lintel
    double connecting_door_probability = 0.3;  ///< chance of a door between neighbouring rooms
    double furniture_per_m2 = 0.25;      ///< furniture items tried per m^2 of room floor
    double body_radius_m = 0.35;         ///< furniture keeps a path this wide (each side) between the doors

    template <class V>
    void visitFields(V& v) {
      v("seed", seed); v("size_m", size_m); v("ceiling_height_m", ceiling_height_m);
      v("wall_thickness_m", wall_thickness_m); v("slab_thickness_m", slab_thickness_m); v("hall_depth_m", hall_depth_m);
      v("corridor_width_min_m", corridor_width_min_m); v("corridor_width_max_m", corridor_width_max_m);
      v("cross_corridors", cross_corridors); v("room_width_min_m", room_width_min_m);
      v("room_width_max_m", room_width_max_m); v("middle_row_depth_min_m", middle_row_depth_min_m);
      v("middle_row_depth_max_m", middle_row_depth_max_m); v("door_width_min_m", door_width_min_m);
      v("door_width_max_m", door_width_max_m); v("door_height_m", door_height_m);
      v("connecting_door_probability", connecting_door_probability); v("furniture_per_m2", furniture_per_m2);
      v("body_radius_m", body_radius_m);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// The default office (40 x 30 m, 2.7 m ceiling).
  ProceduralOffice() : config_() {}
  /// An office from explicit parameters (validate() them first).
  explicit ProceduralOffice(Config config) : config_(std::move(config)) {}

  /// Builds the world (start region: the hall). Deterministic in config (including the seed).
  World generate() const;
  /// The layout generate() builds: hall, corridors, rooms and doors.
  OfficePlan plan() const;

 private:
  Config config_;
};

}  // namespace murmur::scene
