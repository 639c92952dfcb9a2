#pragma once

#include <cstdint>
#include <vector>

#include "common/dds/dds_node.h"
#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include "idl/point_deltaPubSubTypes.h"
#include "robot_agent/fulldata/point_batch.h"

namespace murmur::robot_agent {

/// Baseline E2's point sharing (idl/point_delta.idl) on the TEAM domain: a writer that sends
/// asynchronously through the robot's TEAM participant (RobotBus::teamNode), so points share
/// its flow controller, and with it the link budget, with the map and views, and a reader of
/// the teammates' batches. Real messages the monitor counts. Thin adapter.
class PointBus {
 public:
  /// Creates the endpoints of robot `robot` on `team`, which must outlive the bus. Throws
  /// dds::DdsError.
  PointBus(dds::DdsNode& team, std::uint16_t robot);

  /// Publishes a batch; false if DDS refused it.
  bool publish(const fulldata::PointBatch& batch);
  /// Teammates' batches since the last call (own samples skipped), unvalidated.
  std::vector<fulldata::PointBatch> drain();
  /// Traffic of the writer so far.
  dds::WriterStats stats() const { return writer_.stats(); }
  /// Waits (bounded) until what was written has been acknowledged.
  bool flush(int timeout_ms) { return writer_.waitForAcknowledgments(timeout_ms); }

  /// The wire message of a batch.
  static msg::PointDelta encode(const fulldata::PointBatch& batch);
  /// The plain batch of a message (no validation: FullDataMapper::check does it).
  static fulldata::PointBatch decode(const msg::PointDelta& message);

 private:
  std::uint16_t robot_;
  dds::TypedWriter<msg::PointDeltaPubSubType> writer_;
  dds::TypedReader<msg::PointDeltaPubSubType> reader_;
};

}  // namespace murmur::robot_agent
