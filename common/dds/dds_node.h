#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/dds/dds_config.h"
#include "common/dds/topics.h"

namespace murmur::dds {

/// A DDS entity could not be created (start-up failure: caught in main, logged, exit 1).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One DomainParticipant on one of the two domains, with its publisher, subscriber and
/// topics. SIM participants use shared memory plus UDP loopback; TEAM participants use UDP
/// on the configured interfaces with a flow controller limiting the bytes they send.
/// Writers and readers made from a node must be destroyed before it.
class DdsNode {
 public:
  /// Creates the participant. Throws DdsError naming what failed.
  DdsNode(Domain domain, const DdsConfig& config, const std::string& participant_name);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  /// The topic for a registered type, created on first use.
  eprosima::fastdds::dds::Topic* topic(const std::string& name, const eprosima::fastdds::dds::TypeSupport& type);

  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  const DdsConfig& config() const { return config_; }
  Domain domain() const { return domain_; }
  int domainId() const { return domain_ == Domain::kSim ? config_.sim_domain : config_.team_domain; }

 private:
  Domain domain_;
  DdsConfig config_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace murmur::dds
