#include "monitor/dds/rtps_sent_reader.h"

#include <cstdio>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/statistics/topic_names.hpp>
#include <fastrtps/utils/md5.h>

namespace murmur::monitor {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps::rtps;

namespace {

constexpr std::uint32_t kMaxSize = 4 + 16 + 24 + 8 + 8 + 8;  ///< encapsulation + fields with alignment

void serializeKey(eprosima::fastcdr::Cdr& cdr, RtpsSentSample& s) {
  cdr.serializeArray(s.src_guid.data(), s.src_guid.size());
  cdr << s.locator_kind << s.locator_port;
  cdr.serializeArray(s.locator_address.data(), s.locator_address.size());
}

}  // namespace

RtpsSentType::RtpsSentType() {
  setName("eprosima::fastdds::statistics::Entity2LocatorTraffic");
  m_typeSize = kMaxSize;
  m_isGetKeyDefined = true;
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RtpsSentType::serialize(void* data, frtps::SerializedPayload_t* payload) {
  auto* s = static_cast<RtpsSentSample*>(data);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->max_size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  payload->encapsulation = cdr.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
  try {
    cdr.serialize_encapsulation();
    serializeKey(cdr, *s);
    cdr << s->packet_count << s->byte_count << s->byte_magnitude_order;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  payload->length = static_cast<std::uint32_t>(cdr.getSerializedDataLength());
  return true;
}

bool RtpsSentType::deserialize(frtps::SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RtpsSentSample*>(data);
  try {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    cdr.deserializeArray(s->src_guid.data(), s->src_guid.size());
    cdr >> s->locator_kind >> s->locator_port;
    cdr.deserializeArray(s->locator_address.data(), s->locator_address.size());
    cdr >> s->packet_count >> s->byte_count >> s->byte_magnitude_order;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  return true;
}

std::function<std::uint32_t()> RtpsSentType::getSerializedSizeProvider(void* /*data*/) {
  return [] { return kMaxSize; };
}

void* RtpsSentType::createData() { return new RtpsSentSample(); }

void RtpsSentType::deleteData(void* data) { delete static_cast<RtpsSentSample*>(data); }

bool RtpsSentType::getKey(void* data, frtps::InstanceHandle_t* handle, bool /*force_md5*/) {
  // The key (GUID + locator, 40 bytes) is longer than 16 bytes: its hash is the MD5 of its
  // big-endian CDR form, as fastddsgen's code computes it.
  char key[64] = {};
  eprosima::fastcdr::FastBuffer buffer(key, sizeof key);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS);
  serializeKey(cdr, *static_cast<RtpsSentSample*>(data));
  MD5 md5;  // fastrtps/utils/md5.h declares it in the global namespace
  md5.init();
  md5.update(key, static_cast<unsigned int>(cdr.getSerializedDataLength()));
  md5.finalize();
  for (std::size_t i = 0; i < 16; ++i) handle->value[i] = md5.digest[i];
  return true;
}

WireSample toWireSample(const RtpsSentSample& s) {
  WireSample w;
  for (std::size_t i = 0; i < w.participant.size(); ++i) w.participant[i] = s.src_guid[i];
  char text[96];
  if (s.locator_kind == 1) {
    std::snprintf(text, sizeof text, "UDPv4:%u.%u.%u.%u:%u", s.locator_address[12], s.locator_address[13], s.locator_address[14],
                  s.locator_address[15], s.locator_port);
  } else {
    std::snprintf(text, sizeof text, "kind%d:", s.locator_kind);
    std::string hex = text;
    for (std::uint8_t b : s.locator_address) {
      std::snprintf(text, sizeof text, "%02x", b);
      hex += text;
    }
    std::snprintf(text, sizeof text, ":%u", s.locator_port);
    w.locator = hex + text;
  }
  if (w.locator.empty()) w.locator = text;
  w.port = s.locator_port;
  w.payload_bytes = kRtpsSentPayloadBytes;
  w.packets = s.packet_count;
  // byte_count is the plain count (it matches the datagrams sent). byte_magnitude_order was 3
  // on every report we saw (counts of 1792..6608 B), so it is no multiplier: ignored.
  w.bytes = s.byte_count;
  return w;
}

RtpsSentReader::RtpsSentReader(dds::DdsNode& node, std::size_t queue_capacity)
    : node_(node), type_(new RtpsSentType()), queue_(queue_capacity) {
  // A participant with statistics enabled has Fast DDS's own type under this name; reading its
  // samples into RtpsSentSample would be wrong, so refuse (the monitor never enables them).
  const fdds::TypeSupport registered = node.participant()->find_type(type_.get_type_name());
  if (!registered.empty() && registered.get() != type_.get())
    throw dds::DdsError("the statistics type is already registered on the monitor's TEAM participant "
                        "(FASTDDS_STATISTICS or fastdds.statistics set for the monitor?)");
  fdds::Topic* topic = node.topic(eprosima::fastdds::statistics::RTPS_SENT_TOPIC, type_);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;  // counters are cumulative: the newest report of an instance is enough
  // One instance per (participant, destination locator): a robot alone reports some 40
  // locators (its discovery peers), more than the default limit of 10 instances.
  qos.resource_limits().max_instances = 0;  // 0 = unlimited
  qos.resource_limits().max_samples = 0;
  qos.resource_limits().max_samples_per_instance = 1;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.data_sharing().off();
  reader_ = node.subscriber()->create_datareader(topic, qos, this);
  if (reader_ == nullptr) throw dds::DdsError("cannot create the RTPS_SENT statistics reader");
}

RtpsSentReader::~RtpsSentReader() {
  reader_->set_listener(nullptr);
  node_.subscriber()->delete_datareader(reader_);
}

std::vector<WireSample> RtpsSentReader::drain() { return queue_.drain(); }

int RtpsSentReader::matchedWriters() const {
  fdds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

void RtpsSentReader::on_data_available(fdds::DataReader* reader) {
  try {
    for (;;) {
      RtpsSentSample sample;
      fdds::SampleInfo info;
      if (reader->take_next_sample(&sample, &info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) break;
      if (info.valid_data) queue_.push(toWireSample(sample));
    }
  } catch (...) {
    errors_.fetch_add(1);
  }
}

}  // namespace murmur::monitor
