#include "common/dds/dds_node.h"

#include <ctime>
#include <iostream>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

#include "common/dds/participant_qos.h"
#include "common/dds/qos_presets.h"
#include "common/dds/qos_profiles.h"
#include "common/dds/security_qos.h"

namespace murmur::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

std::mutex& sinkMutex() {
  static std::mutex mutex;
  return mutex;
}
std::function<void(const std::string&)>& sink() {
  static std::function<void(const std::string&)> s = [](const std::string& line) { std::cerr << line << std::endl; };
  return s;
}
void securityLog(const std::string& line) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  if (sink()) sink()(line);
}

/// Fast DDS's console output, except that a security message is passed on once: a refused
/// participant's handshake is retried for as long as it is in range, each retry logging the
/// same error (the "log flood").
class OnceSecurityConsumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const std::string category = entry.context.category != nullptr ? entry.context.category : "";
    if (category.find("SECURITY") == std::string::npos && category.find("PKIDH") == std::string::npos &&
        category.find("ACCESS") == std::string::npos && category.find("CRYPTO") == std::string::npos) {
      console_.Consume(entry);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (seen_.size() > 256 || !seen_.insert(category + entry.message).second) return;
    }
    securityLog("[security] Fast DDS " + category + ": " + entry.message + " (repeats of this message are not logged)");
  }

 private:
  fdds::StdoutErrConsumer console_;
  std::mutex mutex_;
  std::set<std::string> seen_;
};

void installSecurityLogFilterOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<OnceSecurityConsumer>());
  });
}

void loadProfilesOnce(const std::string& file) {
  static std::mutex mutex;
  static std::string loaded;
  static bool unset_loaded = false;
  std::lock_guard<std::mutex> lock(mutex);
  if (file.empty() || file == loaded) return;
  if (const std::vector<std::string> problems = profileFileProblems(file); !problems.empty()) {
    std::string text = "dds.profiles_file:";
    for (const std::string& p : problems) text += "\n  " + p;
    throw DdsError(text);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load Fast DDS XML profiles from '" + file + "'");
  if (!unset_loaded) {
    const std::string unset = unsetProfilesXml();
    if (factory->load_XML_profiles_string(unset.c_str(), unset.size()) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw DdsError("cannot load murmur's reference profiles (Fast DDS refused them)");
    unset_loaded = true;
  }
  loaded = file;
}

std::string guidText(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid.guidPrefix;
  return out.str();
}

}  // namespace

void setSecurityLogSink(std::function<void(const std::string&)> s) {
  std::lock_guard<std::mutex> lock(sinkMutex());
  sink() = std::move(s);
}

void DdsNode::AuthListener::onParticipantAuthentication(fdds::DomainParticipant* /*participant*/,
                                                        eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  const bool authorized = info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
  const std::string who = guidText(info.guid);
  if (authorized) {
    std::ostringstream line;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++stats_.authorized;
      refused_.erase(who);
      stats_.last_authorized_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      line.setf(std::ios::fixed);
      line.precision(2);
      line << "[security] " << self_ << ": authenticated TEAM participant " << who << " " << stats_.last_authorized_s
           << " s after start (authentication " << stats_.authorized << ")";
    }
    // One line per (re-)authentication: when a teammate's handshake completed tells a slow
    // join, or a slow re-join after a partition, from a slow catch-up (docs/security.md).
    securityLog(line.str());
    return;
  }
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.refusals;
    if (refused_.size() < 4096 && refused_.insert(who).second) {
      ++stats_.refused_participants;
      first = true;
    }
  }
  // Fast DDS does not tell the application why; its own (deduplicated) security message above
  // this line names the check that failed.
  if (first)
    securityLog("[security] " + self_ + ": refused TEAM participant " + who +
                " (failed authentication or access control: no certificate from the team's identity CA, or a certificate or "
                "permissions from another CA; it receives nothing and is not logged again)");
}

AuthenticationStats DdsNode::AuthListener::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

DdsNode::DdsNode(Domain domain, const DdsConfig& config, const std::string& participant_name) : domain_(domain), config_(config) {
  loadProfilesOnce(config.profiles_file);
  fdds::DomainParticipantQos qos = participantQos(domain, config, participant_name);
  const SecurityConfig& security = config.security;
  secured_ = domain == Domain::kTeam && security.enabled;
  const std::string member = security.member.empty() ? participant_name : security.member;
  if (secured_) {
    const std::vector<CredentialFinding> findings =
        checkCredentials(securityFiles(security.certs_dir, member), member, config.team_domain, static_cast<std::int64_t>(std::time(nullptr)));
    if (!findings.empty()) {
      std::string text = "TEAM security: member " + member + "'s credentials cannot authenticate:";
      for (const CredentialFinding& f : findings) text += "\n  " + f.reason;
      throw DdsError(text);
    }
    applySecurity(qos, security, member);
    installSecurityLogFilterOnce();
    auth_listener_ = std::make_unique<AuthListener>(member);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domainId()), qos, auth_listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr)
    throw DdsError("cannot create the " + std::string(domain == Domain::kSim ? "SIM" : "TEAM") + " participant on domain " +
                   std::to_string(domainId()) + (secured_ ? " with DDS-Security (see the Fast DDS security message above)"
                                                          : " (transport or flow controller settings rejected; see Fast DDS log above)"));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  data_publisher_ = publisher_;
  data_subscriber_ = subscriber_;
  if (secured_) {
    // docs/security.md: robot K's grant allows publishing only in partition robot_K and
    // subscribing in robot_*; this binds a sample to its authenticated sender.
    fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(member.c_str());
    fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(kTeamReaderPartition);
    data_publisher_ = participant_->create_publisher(pub_qos);
    data_subscriber_ = participant_->create_subscriber(sub_qos);
  }
  if (publisher_ == nullptr || subscriber_ == nullptr || data_publisher_ == nullptr || data_subscriber_ == nullptr) {
    destroy();
    throw DdsError("cannot create publisher/subscriber on domain " + std::to_string(domainId()));
  }
}

void DdsNode::destroy() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

DdsNode::~DdsNode() { destroy(); }

AuthenticationStats DdsNode::authenticationStats() const { return auth_listener_ ? auth_listener_->stats() : AuthenticationStats{}; }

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

fdds::DataWriterQos DdsNode::withWriterProfile(Topic topic, const fdds::DataWriterQos& murmur) {
  if (config_.profiles_file.empty()) return murmur;
  const std::string name = writerProfileName(topic);
  fdds::DataWriterQos profile;
  fdds::DataWriterQos unset;
  if (data_publisher_->get_datawriter_qos_from_profile(name, profile) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK ||
      data_publisher_->get_datawriter_qos_from_profile(kUnsetWriterProfile, unset) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    return murmur;
  return mergeWriterProfile(topic, murmur, profile, unset, name);
}

fdds::DataReaderQos DdsNode::withReaderProfile(Topic topic, const fdds::DataReaderQos& murmur) {
  if (config_.profiles_file.empty()) return murmur;
  const std::string name = readerProfileName(topic);
  fdds::DataReaderQos profile;
  fdds::DataReaderQos unset;
  if (data_subscriber_->get_datareader_qos_from_profile(name, profile) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK ||
      data_subscriber_->get_datareader_qos_from_profile(kUnsetReaderProfile, unset) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    return murmur;
  return mergeReaderProfile(topic, murmur, profile, unset, name);
}

}  // namespace murmur::dds
