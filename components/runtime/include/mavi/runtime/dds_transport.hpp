#pragma once
// The Fast DDS side of the runtime, behind a small interface so that only dds_transport.cpp sees
// Fast DDS's headers. One DdsParticipant per process; one writer and at most one reader per topic.
//
// Transport defaults (why they differ from Fast DDS's): see dds_transport.cpp.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mavi/runtime/qos.hpp"
#include "mavi/runtime/time.hpp"

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace mavi {

struct DiscoveryConfig {
  enum class Mode { kMulticast, kStaticPeers, kServer };
  Mode mode = Mode::kMulticast;
  std::vector<std::string> peers;  // kStaticPeers: IPv4 addresses of the other hosts
  std::string server;              // kServer: "ip:port" of a fast-discovery-server
};

struct DdsOptions {
  int domain_id = 0;
  std::string participant_name = "mavi";
  DiscoveryConfig discovery;
};

class DdsWriter {
 public:
  virtual ~DdsWriter() = default;
  // Serializes and sends `sample` (a T of this topic's type).
  virtual bool write(const void* sample) = 0;
  // Readers in other participants (other processes) that currently match this writer.
  virtual int remote_readers() const = 0;
  // Waits up to `max_wait` for reliable readers to acknowledge everything written; false if some
  // did not in time.
  virtual bool flush(Duration max_wait) = 0;
};

class DdsReader {
 public:
  virtual ~DdsReader() = default;
  virtual std::uint64_t deadline_misses() const = 0;
  virtual std::uint64_t samples_lost() const = 0;
};

class DdsParticipant {
 public:
  explicit DdsParticipant(const DdsOptions& options);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  // `type` is the fastddsgen PubSubType of the topic's message; registered once per type name.
  std::unique_ptr<DdsWriter> create_writer(
      const std::string& topic, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type,
      const Qos& qos);
  // Samples from other processes are taken on a Fast DDS thread into objects made by
  // `make_sample` and handed to `on_sample`, which must only queue work. Samples written by this
  // participant itself are dropped: in-process subscribers already got them without DDS.
  std::unique_ptr<DdsReader> create_reader(
      const std::string& topic, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type,
      const Qos& qos, std::function<std::shared_ptr<void>()> make_sample,
      std::function<void(std::shared_ptr<void>)> on_sample);

  int domain_id() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// "scan" -> "rt/scan", "/robot/scan" -> "rt/robot/scan", as ROS 2 maps topic names onto DDS.
std::string dds_topic_name(const std::string& topic);

}  // namespace mavi
