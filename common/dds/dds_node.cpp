#include "common/dds/dds_node.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "common/dds/participant_qos.h"

namespace murmur::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

void loadProfilesOnce(const std::string& file) {
  static std::mutex mutex;
  static std::string loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (file.empty() || file == loaded) return;
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load Fast DDS XML profiles from '" + file + "'");
  loaded = file;
}

}  // namespace

DdsNode::DdsNode(Domain domain, const DdsConfig& config, const std::string& participant_name) : domain_(domain), config_(config) {
  loadProfilesOnce(config.profiles_file);
  const fdds::DomainParticipantQos qos = participantQos(domain, config, participant_name);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domainId()), qos);
  if (participant_ == nullptr)
    throw DdsError("cannot create the " + std::string(domain == Domain::kSim ? "SIM" : "TEAM") + " participant on domain " +
                   std::to_string(domainId()) + " (transport or flow controller settings rejected; see Fast DDS log above)");
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create publisher/subscriber on domain " + std::to_string(domainId()));
  }
}

DdsNode::~DdsNode() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* DdsNode::topic(const std::string& name, const fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  if (participant_->find_type(type.get_type_name()).empty() && type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot register type " + type.get_type_name());
  fdds::Topic* created = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) throw DdsError("cannot create topic " + name);
  topics_[name] = created;
  return created;
}

}  // namespace murmur::dds
