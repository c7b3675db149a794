#include "raw_dds_pair.hpp"

#include <signal.h>

#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <mutex>
#include <thread>

#include "mavi_msgs/msg/BenchPayload.h"
#include "mavi_msgs/msg/BenchPayloadPubSubTypes.h"

namespace mavi::bench {
namespace {

namespace dds = eprosima::fastdds::dds;
using Payload = mavi_msgs::msg::BenchPayload;
using namespace std::chrono_literals;

class Endpoints {
 public:
  Endpoints(int domain, const char* out_topic, const char* in_topic,
            dds::DataReaderListener* listener) {
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
        domain, dds::PARTICIPANT_QOS_DEFAULT);
    dds::TypeSupport type(new mavi_msgs::msg::BenchPayloadPubSubType());
    type.register_type(participant_);
    auto* out = participant_->create_topic(out_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* in = participant_->create_topic(in_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    wq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    wq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 1;
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    rq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    rq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 1;
    writer_ =
        participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT)->create_datawriter(out, wq);
    reader_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT)
                  ->create_datareader(in, rq, listener);
  }
  ~Endpoints() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  dds::DataWriter* writer() { return writer_; }
  bool matched() {
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count > 0;
  }

 private:
  dds::DomainParticipant* participant_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

class AckListener : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        seq_ = sample_.seq();
        latency_ns_ = sample_.send_time_ns();
      }
      cv_.notify_one();
    }
  }
  std::optional<std::int64_t> wait(std::uint64_t seq) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, 2s, [&] { return seq_ == seq; })) return std::nullopt;
    return latency_ns_;
  }

 private:
  Payload sample_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t seq_ = ~0ull;
  std::int64_t latency_ns_ = 0;
};

class EchoListener : public dds::DataReaderListener {
 public:
  dds::DataWriter* ack_writer = nullptr;
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ack_.seq(sample_.seq());
      ack_.send_time_ns(monotonic_ns() - sample_.send_time_ns());
      ack_writer->write(&ack_);
    }
  }

 private:
  Payload sample_;
  Payload ack_;
};

}  // namespace

void run_raw_dds(int domain) {
  const int child = spawn_self({"--echo", "raw_dds", "--domain", std::to_string(domain)});
  {
    AckListener listener;
    Endpoints endpoints(domain, "raw_bench_data", "raw_bench_ack", &listener);
    for (int i = 0; i < 1000 && !endpoints.matched(); ++i) std::this_thread::sleep_for(10ms);
    std::this_thread::sleep_for(200ms);
    Payload p;
    for (const Case& c : cases()) {
      run_case("raw_dds", c, [&](std::size_t bytes, std::uint64_t seq) {
        p.seq(seq);
        p.data().assign(bytes, static_cast<std::uint8_t>(seq));
        p.send_time_ns(monotonic_ns());
        endpoints.writer()->write(&p);
        return listener.wait(seq);
      });
    }
  }
  stop_child(child);
}

int run_raw_dds_echo(int domain) {
  EchoListener listener;
  Endpoints endpoints(domain, "raw_bench_ack", "raw_bench_data", &listener);
  listener.ack_writer = endpoints.writer();
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  int sig = 0;
  sigwait(&set, &sig);
  return 0;
}

}  // namespace mavi::bench
