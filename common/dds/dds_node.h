#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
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

/// Where security events go (one line each, already deduplicated); default: standard error.
/// Set it before the first secured node is made; thread-safe to call, not to race with nodes.
void setSecurityLogSink(std::function<void(const std::string&)> sink);

/// Remote TEAM participants refused by authentication, as this node saw them.
struct AuthenticationStats {
  std::uint64_t authorized = 0;          ///< remote participants authenticated
  std::uint64_t refused_participants = 0;  ///< distinct remote participants refused (each logged once)
  std::uint64_t refusals = 0;            ///< refusal events including Fast DDS's retries
  /// Seconds from this node's start to its latest authentication of a remote participant (-1: none yet).
  double last_authorized_s = -1.0;
};

/// One DomainParticipant on one of the two domains, with its publisher, subscriber and
/// topics. SIM participants use shared memory plus UDP loopback; TEAM participants use UDP
/// on the configured interfaces with a flow controller limiting the bytes they send. With
/// `config.security.enabled` the TEAM participant (never SIM) uses DDS-Security with the
/// member's credentials (checked before start, each problem named in words), its data
/// writers publish in the member's partition and its data readers read `robot_*`.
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
  /// Publisher in the default partition (unsecured use, builtin-like topics).
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  /// Subscriber in the default partition (e.g. Fast DDS statistics topics).
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  /// Publisher for murmur topics: the member's partition when secured, else publisher().
  eprosima::fastdds::dds::Publisher* dataPublisher() { return data_publisher_; }
  /// Subscriber for murmur topics: partition `robot_*` when secured, else subscriber().
  eprosima::fastdds::dds::Subscriber* dataSubscriber() { return data_subscriber_; }
  const DdsConfig& config() const { return config_; }
  /// `murmur`, the topic's QoS, with the user's profile of it (dds.profiles_file) merged over it
  /// (dds::mergeWriterProfile); unchanged without one. Throws DdsError for a profile TEAM refuses.
  eprosima::fastdds::dds::DataWriterQos withWriterProfile(Topic topic, const eprosima::fastdds::dds::DataWriterQos& murmur);
  eprosima::fastdds::dds::DataReaderQos withReaderProfile(Topic topic, const eprosima::fastdds::dds::DataReaderQos& murmur);
  Domain domain() const { return domain_; }
  int domainId() const { return domain_ == Domain::kSim ? config_.sim_domain : config_.team_domain; }
  /// True if this participant uses DDS-Security.
  bool secured() const { return secured_; }
  /// Authentication outcomes of remote participants so far (thread-safe).
  AuthenticationStats authenticationStats() const;

 private:
  class AuthListener : public eprosima::fastdds::dds::DomainParticipantListener {
   public:
    explicit AuthListener(std::string self) : self_(std::move(self)), start_(std::chrono::steady_clock::now()) {}
    void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                     eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
    AuthenticationStats stats() const;

   private:
    std::string self_;
    std::chrono::steady_clock::time_point start_;
    mutable std::mutex mutex_;
    std::set<std::string> refused_;
    AuthenticationStats stats_;
  };

  void destroy();

  Domain domain_;
  DdsConfig config_;
  bool secured_ = false;
  std::unique_ptr<AuthListener> auth_listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::Publisher* data_publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* data_subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace murmur::dds
