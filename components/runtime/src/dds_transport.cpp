#include "mavi/runtime/dds_transport.hpp"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <mutex>
#include <stdexcept>

#include "dds_transport_tuning.hpp"
#include "mavi/runtime/topic_name.hpp"

namespace mavi {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

std::string dds_topic_name(const std::string& topic) { return "rt/" + normalize_topic_name(topic); }

namespace {

eprosima::fastrtps::Duration_t to_dds_duration(Duration d) {
  if (d.count() <= 0) return eprosima::fastrtps::c_TimeInfinite;
  return eprosima::fastrtps::Duration_t(to_seconds(d));
}

template <class EndpointQos>
void apply_common(const Qos& qos, EndpointQos& out) {
  out.reliability().kind = qos.reliability == Qos::Reliability::kReliable
                               ? dds::RELIABLE_RELIABILITY_QOS
                               : dds::BEST_EFFORT_RELIABILITY_QOS;
  out.durability().kind = qos.durability == Qos::Durability::kTransientLocal
                              ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : dds::VOLATILE_DURABILITY_QOS;
  out.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  out.history().depth = qos.depth;
  out.deadline().period = to_dds_duration(qos.deadline);
  out.liveliness().kind = qos.liveliness == Qos::Liveliness::kAutomatic
                              ? dds::AUTOMATIC_LIVELINESS_QOS
                              : dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  out.liveliness().lease_duration = to_dds_duration(qos.liveliness_lease);
}

rtps::Locator_t ipv4_locator(const std::string& address, std::uint32_t port) {
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address)) {
    throw std::runtime_error("'" + address + "' is not an IPv4 address");
  }
  locator.port = port;
  return locator;
}

}  // namespace

struct DdsParticipant::Impl {
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  rtps::GuidPrefix_t own_prefix;
  std::mutex mutex;
  std::map<std::string, dds::Topic*> topics;
  std::map<std::string, dds::TypeSupport> types;

  ~Impl() {
    if (!participant) return;
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  dds::Topic* topic(const std::string& name, std::unique_ptr<dds::TopicDataType> type) {
    std::lock_guard<std::mutex> lock(mutex);
    const std::string type_name = type->getName();
    if (!types.count(type_name)) {
      dds::TypeSupport support(type.release());
      if (participant->register_type(support) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("cannot register DDS type " + type_name);
      }
      types.emplace(type_name, support);
    }
    const std::string dds_name = dds_topic_name(name);
    auto it = topics.find(dds_name);
    if (it != topics.end()) {
      if (it->second->get_type_name() != type_name) {
        throw std::runtime_error("topic '" + name + "' is already used with type " +
                                 it->second->get_type_name() + ", not " + type_name);
      }
      return it->second;
    }
    dds::Topic* t = participant->create_topic(dds_name, type_name, dds::TOPIC_QOS_DEFAULT);
    if (!t) throw std::runtime_error("cannot create DDS topic " + dds_name);
    topics.emplace(dds_name, t);
    return t;
  }
};

namespace {

class Writer final : public DdsWriter, private dds::DataWriterListener {
 public:
  Writer(dds::Publisher* publisher, dds::Topic* topic, const Qos& qos,
         const rtps::GuidPrefix_t& own_prefix)
      : publisher_(publisher), own_prefix_(own_prefix) {
    dds::DataWriterQos wq = publisher->get_default_datawriter_qos();
    apply_common(qos, wq);
    tune_writer_qos(wq);
    writer_ = publisher->create_datawriter(topic, wq, this, dds::StatusMask::publication_matched());
    if (!writer_) throw std::runtime_error("cannot create DDS writer on " + topic->get_name());
  }
  ~Writer() override {
    writer_->set_listener(nullptr);
    publisher_->delete_datawriter(writer_);
  }
  bool write(const void* sample) override { return writer_->write(const_cast<void*>(sample)); }
  int remote_readers() const override { return remote_readers_.load(); }
  bool flush(Duration max_wait) override {
    return writer_->wait_for_acknowledgments(
               eprosima::fastrtps::Duration_t(to_seconds(max_wait))) == ReturnCode_t::RETCODE_OK;
  }

 private:
  void on_publication_matched(dds::DataWriter*,
                              const dds::PublicationMatchedStatus& status) override {
    const rtps::GUID_t reader = rtps::iHandle2GUID(status.last_subscription_handle);
    if (reader.guidPrefix == own_prefix_) return;
    remote_readers_ += status.current_count_change;
  }

  dds::Publisher* publisher_;
  dds::DataWriter* writer_ = nullptr;
  const rtps::GuidPrefix_t own_prefix_;
  std::atomic<int> remote_readers_{0};
};

class Reader final : public DdsReader, private dds::DataReaderListener {
 public:
  Reader(dds::Subscriber* subscriber, dds::Topic* topic, const Qos& qos,
         const rtps::GuidPrefix_t& own_prefix, std::function<std::shared_ptr<void>()> make_sample,
         std::function<void(std::shared_ptr<void>)> on_sample)
      : subscriber_(subscriber),
        own_prefix_(own_prefix),
        make_sample_(std::move(make_sample)),
        on_sample_(std::move(on_sample)) {
    dds::DataReaderQos rq = subscriber->get_default_datareader_qos();
    apply_common(qos, rq);
    tune_reader_qos(rq);
    dds::StatusMask mask = dds::StatusMask::data_available();
    mask << dds::StatusMask::requested_deadline_missed() << dds::StatusMask::sample_lost();
    reader_ = subscriber->create_datareader(topic, rq, this, mask);
    if (!reader_) throw std::runtime_error("cannot create DDS reader on " + topic->get_name());
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  std::uint64_t deadline_misses() const override { return deadline_misses_.load(); }
  std::uint64_t samples_lost() const override { return samples_lost_.load(); }

 private:
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    for (;;) {
      if (!spare_) spare_ = make_sample_();
      if (reader->take_next_sample(spare_.get(), &info) != ReturnCode_t::RETCODE_OK) break;
      if (!info.valid_data) continue;
      // Our own participant's samples were already delivered in-process, without DDS.
      if (info.sample_identity.writer_guid().guidPrefix == own_prefix_) continue;
      on_sample_(std::move(spare_));
      spare_.reset();
    }
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const dds::RequestedDeadlineMissedStatus&) override {
    ++deadline_misses_;
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus&) override { ++samples_lost_; }

  dds::Subscriber* subscriber_;
  dds::DataReader* reader_ = nullptr;
  const rtps::GuidPrefix_t own_prefix_;
  std::function<std::shared_ptr<void>()> make_sample_;
  std::function<void(std::shared_ptr<void>)> on_sample_;
  std::shared_ptr<void> spare_;  // only touched on the listener thread
  std::atomic<std::uint64_t> deadline_misses_{0};
  std::atomic<std::uint64_t> samples_lost_{0};
};

}  // namespace

DdsParticipant::DdsParticipant(const DdsOptions& options) : impl_(std::make_unique<Impl>()) {
  dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
  pq.name(options.participant_name);
  tune_participant_transports(pq);

  auto& builtin = pq.wire_protocol().builtin;
  // Faster discovery than Fast DDS's defaults (5 announcements 100 ms apart, then one every 3 s):
  // under load a lost announcement otherwise left a late joiner undiscovered for 3 s. A robot's
  // handful of participants makes the extra traffic negligible.
  builtin.discovery_config.initial_announcements.count = 10;
  builtin.discovery_config.initial_announcements.period =
      eprosima::fastrtps::Duration_t(0, 50'000'000);
  builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
  switch (options.discovery.mode) {
    case DiscoveryConfig::Mode::kMulticast:
      break;
    case DiscoveryConfig::Mode::kStaticPeers:
      // Unicast discovery to every listed host (port 0: Fast DDS tries the well-known ports of
      // the first participants of the domain on each). Multicast stays on where it works.
      builtin.initialPeersList.push_back(ipv4_locator("127.0.0.1", 0));
      for (const auto& peer : options.discovery.peers) {
        builtin.initialPeersList.push_back(ipv4_locator(peer, 0));
      }
      break;
    case DiscoveryConfig::Mode::kServer: {
      const std::string& server = options.discovery.server;
      const auto colon = server.rfind(':');
      if (colon == std::string::npos) {
        throw std::runtime_error("discovery server '" + server + "' must be ip:port");
      }
      int port = -1;
      try {
        port = std::stoi(server.substr(colon + 1));
      } catch (const std::exception&) {
      }
      if (port < 1 || port > 65535) {
        throw std::runtime_error("discovery server '" + server + "': port must be in [1, 65535]");
      }
      builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
      rtps::RemoteServerAttributes remote;
      // The GUID prefix of `fast-discovery-server -i 0`.
      remote.ReadguidPrefix("44.53.00.5f.45.50.52.4f.53.49.4d.41");
      remote.metatrafficUnicastLocatorList.push_back(
          ipv4_locator(server.substr(0, colon), static_cast<std::uint32_t>(port)));
      builtin.discovery_config.m_DiscoveryServers.push_back(remote);
      break;
    }
  }

  auto* factory = dds::DomainParticipantFactory::get_instance();
  impl_->participant = factory->create_participant(options.domain_id, pq);
  if (!impl_->participant) {
    throw std::runtime_error("cannot create a DDS participant on domain " +
                             std::to_string(options.domain_id));
  }
  impl_->own_prefix = impl_->participant->guid().guidPrefix;
  impl_->publisher = impl_->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!impl_->publisher || !impl_->subscriber)
    throw std::runtime_error("cannot create DDS publisher/subscriber");
}

DdsParticipant::~DdsParticipant() = default;

int DdsParticipant::domain_id() const { return impl_->participant->get_domain_id(); }

std::unique_ptr<DdsWriter> DdsParticipant::create_writer(const std::string& topic,
                                                         std::unique_ptr<dds::TopicDataType> type,
                                                         const Qos& qos) {
  dds::Topic* t = impl_->topic(topic, std::move(type));
  return std::make_unique<Writer>(impl_->publisher, t, qos, impl_->own_prefix);
}

std::unique_ptr<DdsReader> DdsParticipant::create_reader(
    const std::string& topic, std::unique_ptr<dds::TopicDataType> type, const Qos& qos,
    std::function<std::shared_ptr<void>()> make_sample,
    std::function<void(std::shared_ptr<void>)> on_sample) {
  dds::Topic* t = impl_->topic(topic, std::move(type));
  return std::make_unique<Reader>(impl_->subscriber, t, qos, impl_->own_prefix,
                                  std::move(make_sample), std::move(on_sample));
}

}  // namespace mavi
