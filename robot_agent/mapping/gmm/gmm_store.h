#pragma once

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "common/config/config_issues.h"
#include "robot_agent/mapping/gaussian_component.h"
#include "robot_agent/mapping/gmm/aabb.h"

namespace murmur::mapping {

/// The global GMM (Sec. IV-C): components by id with a uniform hash grid over their
/// k-sigma bounding boxes for box queries, and contiguous arrays of every entry's boxes for
/// queries whose walk of the index would cost more (the refill's beam queries). The index holds entry pointers
/// (stable: node-based map), so a query looks no id up. Pure in-memory structure; not
/// thread-safe.
class GmmStore {
 public:
  /// Parameters, with working defaults (docs/mapping.md).
  struct Config {
    float index_cell_m = 1.0F;  ///< edge of the hash-grid cells of the spatial index
    float sigma_extent = 3.0F;  ///< ellipsoid indexed: (x-mu)^T Sigma^-1 (x-mu) <= sigma_extent^2
    int max_cells_per_component = 512;  ///< larger boxes go to a list scanned on every query
    /// A query tests every entry's box (contiguous) instead of walking the index when the cells
    /// it would visit, times this, exceed the number of entries: the cost of one cell's hash
    /// lookup and list, in box tests (docs/benchmarks/mapping_grid.md). It always does when they exceed the
    /// index's cells; 0: only then.
    float scan_cell_cost = 16.0F;

    /// Lists every field with its YAML key.
    template <class V>
    void visitFields(V& v) {
      v("index_cell_m", index_cell_m);
      v("sigma_extent", sigma_extent);
      v("max_cells_per_component", max_cells_per_component);
      v("scan_cell_cost", scan_cell_cost);
    }
    /// Reports out-of-range values.
    void validate(config::Issues& issues) const;
  };

  /// A stored component with what the store derives from it.
  struct Entry {
    GaussianComponent component;  ///< as inserted, covariance symmetrised
    Eigen::Matrix3f information;  ///< covariance inverse
    Aabb box_W;                   ///< bounding box of the sigma_extent ellipsoid
    Aabb beam_box_W;              ///< box_W merged with the sensor origin: holds every sampled beam
  };

  /// Outcome of insert/update.
  enum class Status { kOk, kDuplicateId, kUnknownId, kInvalidComponent };

  /// An empty store with the default config.
  GmmStore();
  /// An empty store. Asserts a valid config.
  explicit GmmStore(const Config& config);

  /// The config in use.
  const Config& config() const { return config_; }
  /// Adds a new component; kDuplicateId if the id exists, kInvalidComponent if not finite/SPD.
  Status insert(const GaussianComponent& component);
  /// Replaces the component with the same id; kUnknownId if absent.
  Status update(const GaussianComponent& component);
  /// Sets the support of `id`; false if absent.
  bool setSupport(ComponentId id, float support);
  /// Adds `delta` to the support of `id`; false if absent.
  bool addSupport(ComponentId id, float delta);
  /// Removes `id`; false if absent.
  bool erase(ComponentId id);
  /// Removes everything.
  void clear();

  /// The entry of `id`, or nullptr. Valid until that component is erased.
  const Entry* find(ComponentId id) const;
  /// Number of components.
  std::size_t size() const { return entries_.size(); }
  /// Heap memory held by the store (entries, hash tables, index lists), bytes, estimated.
  std::size_t memoryBytes() const;

  /// Entries whose ellipsoid box meets `box_W`, sorted by id (deterministic). Clears `out`;
  /// a non-finite box meets nothing.
  void queryBox(const Aabb& box_W, std::vector<const Entry*>& out) const;
  /// Entries whose beam box (ellipsoid box plus sensor origin) meets `box_W`, sorted by id.
  void queryBeamBox(const Aabb& box_W, std::vector<const Entry*>& out) const;
  /// All entries sorted by id.
  std::vector<const Entry*> all() const;

  /// Checks a component: finite fields, support >= 0, symmetric positive-definite covariance.
  static bool isValid(const GaussianComponent& component);
  /// Bounding box of the k-sigma ellipsoid of `component`.
  static Aabb ellipsoidBox(const GaussianComponent& component, float sigma_extent);
  /// The ellipsoid's box merged with the sensor origin: holds every beam sampled from `component`.
  static Aabb beamBox(const GaussianComponent& component, float sigma_extent);

 private:
  using CellKey = std::uint64_t;
  struct Node {  // an entry and its slot in scan_
    Entry entry;
    std::size_t slot = 0;
  };
  /// Every entry's boxes in parallel arrays, for whole-store scans: a beam scan reads 24 bytes
  /// per entry. In no order; erase moves the last slot into the gap.
  struct Scan {
    std::vector<Aabb> box_W;
    std::vector<Aabb> beam_box_W;
    std::vector<const Node*> node;

    std::size_t size() const { return node.size(); }
    void push(const Node& n);
    void set(std::size_t slot, const Node& n);
    /// Removes `slot`; returns the node moved into it, or nullptr if it was the last.
    const Node* erase(std::size_t slot);
    void clear();
    std::size_t memoryBytes() const;
  };
  struct CellRange {
    Eigen::Vector3i min;
    Eigen::Vector3i max;  // inclusive
  };

  CellRange cellRange(const Aabb& box_W) const;
  static CellKey key(int x, int y, int z);
  void indexAdd(const Entry& entry);
  void indexRemove(const Entry& entry);
  Entry makeEntry(const GaussianComponent& component) const;
  void collect(const Aabb& query_W, bool beam, std::vector<const Entry*>& out) const;

  Config config_;
  std::unordered_map<ComponentId, Node> entries_;
  std::unordered_map<CellKey, std::vector<const Entry*>> cells_;
  std::vector<const Entry*> oversized_;
  Scan scan_;
  Eigen::Vector3f max_beam_reach_m_ = Eigen::Vector3f::Zero();  // grows only: bound on beam_box - box
};

}  // namespace murmur::mapping
