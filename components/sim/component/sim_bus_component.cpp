#include "sim_bus_component.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <stdexcept>

#include "mavi/runtime/params_path.hpp"
#include "mavi/sim/bus_from_layout.hpp"

namespace mavi::sim {
namespace {

BusFaultsAtStart faults_at_start(const Parameters& p) {
  BusFaultsAtStart f;
  for (std::int64_t id : p.get<std::vector<std::int64_t>>("remove")) f.removed.push_back(static_cast<std::uint8_t>(id));
  const auto errors = p.get<std::vector<std::int64_t>>("hardware_errors");
  if (errors.size() % 2 != 0) throw std::invalid_argument("hardware_errors: pairs of [id, bits], got an odd count");
  for (std::size_t i = 0; i + 1 < errors.size(); i += 2) {
    if (errors[i + 1] < 1 || errors[i + 1] > 255) throw std::invalid_argument("hardware_errors: bits must be in [1, 255]");
    f.hardware_errors.emplace_back(static_cast<std::uint8_t>(errors[i]), static_cast<std::uint8_t>(errors[i + 1]));
  }
  return f;
}

}  // namespace

ComponentDescription SimBusComponent::describe() {
  ComponentDescription d;
  d.summary = "the simulated Dynamixel bus: every device of a bus layout behind a pty, with 1 Mbps line timing";
  d.parameters.declare("bus_file", "robot_bus.yaml", {.description = "bus layout (params/ is searched after the working directory)"})
      .declare("link", "/tmp/mavi_bus", {.description = "symlink to the pty's slave side: the DCM's `port`"})
      .declare("corrupt_fraction", 0.0, {.description = "probability that a reply byte is corrupted", .min = 0, .max = 1})
      .declare("reply_delay_us", 0, {.unit = "us", .description = "extra delay before every reply", .min = 0, .max = 1e6})
      .declare("remove", std::vector<std::int64_t>{}, {.description = "IDs of devices that are not on the bus", .min = 0, .max = 252})
      .declare("hardware_errors", std::vector<std::int64_t>{},
               {.description = "[id, bits, id, bits, ...]: Hardware Error Status raised at start (32 overload, 4 overheating)",
                .min = 0, .max = 255})
      .declare("seed", 1, {.description = "seed of the fault injection", .min = 0, .max = 1e15})
      .declare("realtime_priority", 0,
               {.description = "SCHED_FIFO priority of the serving thread (0: default scheduler); real devices "
                               "answer on their own processors, so on a loaded host this keeps the timing honest",
                .min = 0, .max = 99});
  return d;
}

SimBusComponent::SimBusComponent(ComponentContext& context) : Component(context) {
  std::uint32_t baud = 0;
  bus_ = make_simulated_bus(find_params_file(params().get<std::string>("bus_file"), "bus_file"), faults_at_start(params()), &baud);
  server_ = std::make_unique<PtyBusServer>(bus_, params().get<std::string>("link"), baud);
  PtyBusServer::Faults faults;
  faults.corrupt_fraction = params().get<double>("corrupt_fraction");
  faults.extra_delay = std::chrono::microseconds(params().get<std::int64_t>("reply_delay_us"));
  faults.seed = static_cast<std::uint64_t>(params().get<std::int64_t>("seed"));
  server_->set_faults(faults);
  log().info("serving the bus on " + server_->link_path() + " -> " + server_->slave_path());
}

SimBusComponent::~SimBusComponent() { on_stop(); }

void SimBusComponent::on_start() {
  stop_ = false;
  const int priority = params().get<int>("realtime_priority");
  thread_ = std::thread([this, priority] {
    pthread_setname_np(pthread_self(), "sim_bus");
    if (priority > 0) {
      sched_param param{};
      param.sched_priority = priority;
      if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0) {
        log().warn("cannot get SCHED_FIFO priority " + std::to_string(priority) + ": " + std::strerror(rc) +
                   "; serving with the default scheduler");
      }
    }
    server_->run(stop_);
  });
}

void SimBusComponent::on_stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

static const RegisterComponent<SimBusComponent> kRegistration{"mavi::SimBus"};

}  // namespace mavi::sim
