#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "common/dds/dds_node.h"
#include "common/dds/qos_presets.h"
#include "common/dds/typed_reader.h"

namespace murmur::dds {

/// Cumulative counters of one writer: what it handed to DDS (CDR payload bytes, including
/// the 4-byte encapsulation header; RTPS headers come on top).
struct WriterStats {
  std::uint64_t samples = 0;
  std::uint64_t payload_bytes = 0;
  std::uint64_t failed = 0;  ///< write() calls DDS refused
};

/// Writer of one topic for the generated type `PubSubType` (e.g. murmur::msg::ClockPubSubType).
/// Thread-safe; counts samples and serialized bytes for traffic accounting.
template <class PubSubType>
class TypedWriter {
 public:
  using Message = typename PubSubType::type;

  /// Creates the DataWriter with the topic's preset QoS (TRANSIENT_LOCAL where the topic
  /// offersHistory()) or its XML profile. Throws DdsError.
  TypedWriter(DdsNode& node, Topic topic, int robot = 0)
      : node_(node), type_(new GuardedType<PubSubType>()), name_(dds::topicName(topic, robot)) {
    eprosima::fastdds::dds::Topic* dds_topic = node.topic(name_, type_);
    eprosima::fastdds::dds::DataWriterQos qos = writerQos(topic, node.config());
    // Offered to every reader; only those asking (Durability::kHistory) get the history when
    // their path opens, e.g. seconds after discovery under DDS-Security or after a partition.
    if (offersHistory(topic) && node.config().team.map_history)
      qos.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    qos = node.withWriterProfile(topic, qos);
    writer_ = node.dataPublisher()->create_datawriter(dds_topic, qos, &listener_, eprosima::fastdds::dds::StatusMask::publication_matched());
    if (writer_ == nullptr)
      throw DdsError("cannot create writer for " + name_ +
                     (node.secured() ? " (missing permissions: access control refused publishing it in this member's partition)" : ""));
  }
  ~TypedWriter() { node_.dataPublisher()->delete_datawriter(writer_); }
  TypedWriter(const TypedWriter&) = delete;
  TypedWriter& operator=(const TypedWriter&) = delete;

  /// Publishes one sample; false if DDS refused it (counted in stats().failed).
  bool write(const Message& message) {
    Message copy = message;  // DDS takes a non-const pointer
    const std::uint32_t bytes = type_.get_serialized_size_provider(&copy)();
    if (!writer_->write(&copy)) {
      failed_.fetch_add(1);
      return false;
    }
    samples_.fetch_add(1);
    bytes_.fetch_add(bytes);
    return true;
  }

  /// Serialized size of a message in bytes (what write() would count).
  std::uint32_t serializedSize(const Message& message) const {
    Message copy = message;
    return type_.get_serialized_size_provider(&copy)();
  }

  /// Blocks until every reliable reader acknowledged what was written, or `timeout_ms` passed
  /// (also lets an asynchronous writer drain its queue). True if all was acknowledged.
  bool waitForAcknowledgments(int timeout_ms) {
    const eprosima::fastrtps::Duration_t timeout(timeout_ms / 1000, static_cast<std::uint32_t>(timeout_ms % 1000) * 1000000U);
    return writer_->wait_for_acknowledgments(timeout) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  WriterStats stats() const { return {samples_.load(), bytes_.load(), failed_.load()}; }
  /// Number of readers currently matched.
  int matchedReaders() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  /// Readers matched so far, counting each new match (an unmatch does not lower it; a
  /// re-match after a partition counts again). Grows when a path to a reader opens: with
  /// DDS-Security that is after authentication and the crypto token exchange, separately for
  /// each direction and seconds after discovery on a lossy link (docs/security.md), so a
  /// catch-up written before it grew does not reach that reader (thread-safe).
  std::uint64_t readersMatchedTotal() const { return listener_.matches.load(); }
  const std::string& topicName() const { return name_; }
  eprosima::fastdds::dds::DataWriter* raw() { return writer_; }

 private:
  struct MatchListener : eprosima::fastdds::dds::DataWriterListener {
    void on_publication_matched(eprosima::fastdds::dds::DataWriter* /*writer*/,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
      if (status.current_count_change > 0) matches.fetch_add(static_cast<std::uint64_t>(status.current_count_change));
    }
    std::atomic<std::uint64_t> matches{0};
  };

  MatchListener listener_;  ///< outlives writer_ (deleted in the destructor's body)
  DdsNode& node_;
  mutable eprosima::fastdds::dds::TypeSupport type_;
  std::string name_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<std::uint64_t> samples_{0};
  std::atomic<std::uint64_t> bytes_{0};
  std::atomic<std::uint64_t> failed_{0};
};

}  // namespace murmur::dds
