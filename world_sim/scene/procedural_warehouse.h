#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "world_sim/scene/world.h"

namespace murmur::scene {

/// A straight free corridor of the generated layout, centreline at floor level (frame W, metres).
struct Aisle {
  Eigen::Vector3d start_W;
  Eigen::Vector3d end_W;
  double clear_width_m = 0.0;  ///< width kept free of shelves and clutter around the centreline
};

/// Seeded, deterministic warehouse generator. Frame W: origin at the floor centre, z up, floor top
/// at z = 0, shelf rows along x separated by aisles, optional offices and mezzanine at the +x end.
/// The same Config gives byte-identical triangles on every platform (own RNG, no std distributions).
class ProceduralWarehouse {
 public:
  struct Config {
    std::uint64_t seed = 1;  ///< the same seed gives the same warehouse
    Eigen::Vector3d size_m{40.0, 30.0, 8.0};  ///< outer footprint x, y and wall height
    double wall_thickness_m = 0.2;  ///< exterior walls
    bool roof = false;              ///< close the top (an open top lets the camera see the sky: no return)
    double perimeter_aisle_m = 3.0;      ///< free band between the walls and the shelving
    double aisle_width_m = 3.0;          ///< between shelf rows
    double cross_aisle_m = 3.0;          ///< between segments of one row
    double row_segment_length_m = 20.0;  ///< longest shelf run without a cross aisle
    double shelf_depth_m = 1.2;   ///< across a shelf row
    double shelf_height_m = 4.0;  ///< top of the uprights
    int shelf_levels = 4;         ///< shelf boards per bay
    double bay_length_m = 2.7;           ///< distance between uprights
    double box_fill_probability = 0.6;   ///< chance a bay level holds boxes
    double pillar_spacing_m = 10.0;      ///< columns inside the shelf rows; 0 = none
    double pillar_size_m = 0.4;          ///< square section of a column
    int clutter_count = 30;              ///< loose items against aisle edges and walls
    double clutter_max_size_m = 0.8;     ///< footprint of the largest loose item
    bool offices = true;                 ///< rooms with doors at the +x end
    bool mezzanine = true;               ///< slab over the +x end zone at office height
    double end_zone_depth_m = 6.0;       ///< depth of the offices / mezzanine zone
    double office_height_m = 3.0;        ///< walls of the offices, and the mezzanine's height

    template <class V>
    void visitFields(V& v) {
      v("seed", seed); v("size_m", size_m); v("wall_thickness_m", wall_thickness_m); v("roof", roof);
      v("perimeter_aisle_m", perimeter_aisle_m); v("aisle_width_m", aisle_width_m);
      v("cross_aisle_m", cross_aisle_m); v("row_segment_length_m", row_segment_length_m);
      v("shelf_depth_m", shelf_depth_m); v("shelf_height_m", shelf_height_m); v("shelf_levels", shelf_levels);
      v("bay_length_m", bay_length_m); v("box_fill_probability", box_fill_probability);
      v("pillar_spacing_m", pillar_spacing_m); v("pillar_size_m", pillar_size_m);
      v("clutter_count", clutter_count); v("clutter_max_size_m", clutter_max_size_m); v("offices", offices);
      v("mezzanine", mezzanine); v("end_zone_depth_m", end_zone_depth_m); v("office_height_m", office_height_m);
    }
    void validate(murmur::config::Issues& issues) const;
  };

  /// The default warehouse (the default world of the default scenario).
  ProceduralWarehouse() : config_() {}
  /// A warehouse from explicit parameters (validate() them first).
  explicit ProceduralWarehouse(Config config) : config_(std::move(config)) {}

  /// Builds the world. Deterministic in config (including the seed).
  World generate() const;
  /// Aisles between shelf rows and along the perimeter, free for any sphere narrower than clear_width_m.
  std::vector<Aisle> aisles() const;

 private:
  Config config_;
};

}  // namespace murmur::scene
