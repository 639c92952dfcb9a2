#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/dds/dds_node.h"
#include "common/util/bounded_queue.h"
#include "monitor/traffic/wire_meter.h"

namespace murmur::monitor {

/// Fast DDS's statistics sample Entity2LocatorTraffic (fastdds/statistics/types.idl), as plain
/// values. Debian's libfastrtps ships its type support but not the generated header, so the
/// monitor carries this small hand-written type of the same name and CDR layout.
struct RtpsSentSample {
  std::array<std::uint8_t, 16> src_guid{};  ///< the sending participant's GUID
  std::int32_t locator_kind = 0;            ///< 1 = UDPv4, 2 = UDPv6, 16 = SHM
  std::uint32_t locator_port = 0;
  std::array<std::uint8_t, 16> locator_address{};
  std::uint64_t packet_count = 0;           ///< cumulative
  std::uint64_t byte_count = 0;             ///< cumulative bytes
  std::int16_t byte_magnitude_order = 0;    ///< not a multiplier in Fast DDS 2.9 (ignored)
};

/// CDR size of one RtpsSentSample: encapsulation 4 + GUID 16 + kind 4 + port 4 + address 16 +
/// two counters 8 + 8 + magnitude 2 (the counters fall 8-aligned). A fixed-size type.
constexpr std::uint32_t kRtpsSentPayloadBytes = 62;

/// TopicDataType of RtpsSentSample under the statistics type name.
class RtpsSentType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RtpsSentType();
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override;
};

/// Reader of the RTPS_SENT statistics topic (_fastdds_statistics_rtps_sent) on the TEAM domain:
/// the participants that enable it (property fastdds.statistics or FASTDDS_STATISTICS) report
/// the RTPS datagram bytes they sent per destination locator. Listener -> bounded queue.
class RtpsSentReader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  /// Creates the reader on `node` (TEAM). Throws dds::DdsError.
  RtpsSentReader(dds::DdsNode& node, std::size_t queue_capacity);
  ~RtpsSentReader() override;
  RtpsSentReader(const RtpsSentReader&) = delete;
  RtpsSentReader& operator=(const RtpsSentReader&) = delete;

  /// Reports received since the last call.
  std::vector<WireSample> drain();
  /// Statistics writers matched (0: no robot publishes statistics).
  int matchedWriters() const;

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  dds::DdsNode& node_;
  eprosima::fastdds::dds::TypeSupport type_;
  util::BoundedQueue<WireSample> queue_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<std::uint64_t> errors_{0};
};

/// Converts a report: the GUID's prefix names the participant; the locator is written as text.
WireSample toWireSample(const RtpsSentSample& sample);

}  // namespace murmur::monitor
