#include "dds_transport_tuning.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

namespace mavi {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;

// Why not Fast DDS's builtin transports: their shared-memory segment is 512 KiB, so a 1 MiB or
// 6 MiB sample does not fit, is dropped inside the shared-memory transport and only arrives after
// NACK-driven repairs (measured here: ≈ 10 ms at 1 MiB, ≈ 74 ms at 6 MiB, one way). A 32 MiB
// segment (a few times the largest sample, a 6 MiB stereo pair) removes the repairs: ≈ 0.4 ms and
// ≈ 1.7 ms. 8 MiB was marginal, 16–64 MiB measured the same. UDPv4 stays for other hosts and for
// multicast discovery; it makes Fast DDS fragment at 64 KB, which costs nothing measurable over
// shared memory (smaller fragments do hurt). Data sharing would be faster still, but Fast DDS 2.9
// refuses it for unbounded types, and ROS 2's Image is unbounded.
void tune_participant_transports(dds::DomainParticipantQos& qos) {
  auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
  shm->segment_size(32 * 1024 * 1024);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(shm);
  qos.transport().user_transports.push_back(std::make_shared<rtps::UDPv4TransportDescriptor>());
}

// PREALLOCATED_WITH_REALLOC: plain PREALLOCATED sizes buffers from fastddsgen's bound of 100
// elements per unbounded sequence and then silently delivers nothing larger. Synchronous publish:
// the asynchronous mode adds a thread hop (measured 2× at 64 B). Heartbeat and NACK timings stay at
// their defaults: zeroing them doubled the 1 MiB latency when nothing is lost.
void tune_writer_qos(dds::DataWriterQos& qos) {
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  qos.data_sharing().off();
}

void tune_reader_qos(dds::DataReaderQos& qos) {
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.data_sharing().off();
}

}  // namespace mavi
