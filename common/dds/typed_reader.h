#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "common/dds/dds_node.h"
#include "common/dds/qos_presets.h"
#include "common/util/bounded_queue.h"

namespace murmur::dds {

/// The generated type `PubSubType` with a deserialize that never throws. Fast CDR throws
/// BadParamException out of the generated deserialize for a malformed payload (an unknown
/// encapsulation kind, a bool byte other than 0/1: fuzzing finding 1 in docs/security.md), and
/// Fast DDS 2.9 then leaves the sample at the head of the reader's history, so every later
/// take throws again and the reader receives nothing more (tests/security/test_malformed_sample).
/// Returning false instead makes Fast DDS drop the sample. Failures are counted (thread-safe).
template <class PubSubType>
class GuardedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      if (PubSubType::deserialize(payload, data)) return true;
    } catch (...) {
    }
    failures_.fetch_add(1);
    return false;
  }
  /// Payloads that could not be deserialized so far.
  std::uint64_t failures() const { return failures_.load(); }

 private:
  std::atomic<std::uint64_t> failures_{0};
};

/// Topics whose writers keep their history (the preset's KEEP_LAST depth) for readers that
/// match late, when `TeamTransportConfig::map_history` is on: map deltas, the only TEAM data a
/// teammate cannot rebuild from later samples (docs/security.md, "Late paths").
constexpr bool offersHistory(Topic topic) { return topic == Topic::kMapDelta; }

/// What a reader asks of the samples a writer published before the two matched.
enum class Durability {
  kVolatile,  ///< nothing old (the presets)
  kHistory,   ///< what the writer still holds, if its topic offersHistory() (TRANSIENT_LOCAL)
};

/// A sample as the reader's owner sees it.
template <class Message>
struct Received {
  Message message;
  std::uint32_t serialized_bytes = 0;    ///< CDR payload size of the sample
  std::array<std::uint8_t, 16> writer_guid{};  ///< who wrote it (deduplicate on this, not on robot ids)
  std::int64_t source_timestamp_ns = 0;  ///< writer's wall clock
};

/// Reader of one topic: its listener takes each sample and pushes it into a bounded queue;
/// the owner drains the queue on its own thread (STYLE: no work in DDS callbacks). Nothing
/// received can throw through the callback.
template <class PubSubType>
class TypedReader : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Message = typename PubSubType::type;
  using Queue = util::BoundedQueue<Received<Message>>;
  /// Decides, on the listener thread, whether a received sample enters the queue (rate and
  /// size limits); must be thread-safe and must not throw.
  using Admission = std::function<bool(const Received<Message>&)>;

  /// Creates the DataReader with the topic's preset QoS (or its XML profile); `admit`, if
  /// set, filters samples before they are queued (refusals counted); `durability` kHistory
  /// also takes what matched writers published before the match. Throws DdsError.
  TypedReader(DdsNode& node, Topic topic, std::size_t queue_capacity, int robot = 0, Admission admit = {},
              Durability durability = Durability::kVolatile)
      : node_(node), type_(new GuardedType<PubSubType>()), name_(dds::topicName(topic, robot)), queue_(queue_capacity), admit_(std::move(admit)) {
    eprosima::fastdds::dds::Topic* dds_topic = node.topic(name_, type_);
    // The participant deserializes with the type registered first under this name (ours, a
    // TypedWriter's, or someone else's): count through it when it is a guarded one.
    registered_ = dynamic_cast<const GuardedType<PubSubType>*>(node.participant()->find_type(type_.get_type_name()).get());
    eprosima::fastdds::dds::DataReaderQos qos = readerQos(topic, node.config());
    // Only a writer offering TRANSIENT_LOCAL matches such a reader: ask only where they all do.
    if (durability == Durability::kHistory && offersHistory(topic) && node.config().team.map_history)
      qos.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
    qos = node.withReaderProfile(topic, qos);
    reader_ = node.dataSubscriber()->create_datareader(dds_topic, qos, this);
    if (reader_ == nullptr)
      throw DdsError("cannot create reader for " + name_ +
                     (node.secured() ? " (missing permissions: access control refused subscribing to it in partition robot_*)" : ""));
  }
  ~TypedReader() override {
    reader_->set_listener(nullptr);
    node_.dataSubscriber()->delete_datareader(reader_);
  }
  TypedReader(const TypedReader&) = delete;
  TypedReader& operator=(const TypedReader&) = delete;

  /// Samples received, oldest first.
  Queue& queue() { return queue_; }
  /// The queue, for its counters.
  const Queue& queue() const { return queue_; }
  /// Samples the listener failed to take or decode (counted, never thrown), including
  /// malformed payloads of this type dropped by the participant (shared by its readers of the type).
  std::uint64_t errors() const { return errors_.load() + (registered_ != nullptr ? registered_->failures() : 0); }
  /// Samples the admission function refused (never queued).
  std::uint64_t refused() const { return refused_.load(); }
  /// Number of writers currently matched.
  int matchedWriters() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  const std::string& topicName() const { return name_; }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    try {
      for (;;) {
        Received<Message> received;
        eprosima::fastdds::dds::SampleInfo info;
        if (reader->take_next_sample(&received.message, &info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) break;
        if (!info.valid_data) continue;
        received.serialized_bytes = type_.get_serialized_size_provider(&received.message)();
        const auto& guid = info.sample_identity.writer_guid();
        for (std::size_t i = 0; i < 12; ++i) received.writer_guid[i] = guid.guidPrefix.value[i];
        for (std::size_t i = 0; i < 4; ++i) received.writer_guid[12 + i] = guid.entityId.value[i];
        received.source_timestamp_ns = info.source_timestamp.to_ns();
        if (admit_ && !admit_(received)) {
          refused_.fetch_add(1);
          continue;
        }
        queue_.push(std::move(received));
      }
    } catch (...) {
      errors_.fetch_add(1);
    }
  }

  DdsNode& node_;
  eprosima::fastdds::dds::TypeSupport type_;
  std::string name_;
  Queue queue_;
  Admission admit_;
  const GuardedType<PubSubType>* registered_ = nullptr;  ///< the participant's registered type, if guarded
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<std::uint64_t> errors_{0};
  std::atomic<std::uint64_t> refused_{0};
};

}  // namespace murmur::dds
