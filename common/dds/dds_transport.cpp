#include "dds/dds_transport.hpp"

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <pthread.h>
#include <sched.h>

#include <dds/softloopPubSubTypes.h>
#include <dds/softloopTypeObject.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include "cosim/rate_limited_log.hpp"
#include "dds/checked_type.hpp"
#include "dds/convert.hpp"
#include "dds/qos.hpp"
#include "dds/robot_filter.hpp"
#include "security/security.hpp"

namespace softloop::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// The generated IDL type of each topic, in cosim::Topic order.
template <cosim::Topic T> struct Wire;
template <> struct Wire<cosim::Topic::robot_state> { using Type = msg::RobotState; using PubSub = msg::RobotStatePubSubType; };
template <> struct Wire<cosim::Topic::pose_measurement> { using Type = msg::PoseMeasurement; using PubSub = msg::PoseMeasurementPubSubType; };
template <> struct Wire<cosim::Topic::tendon_command> { using Type = msg::TendonCommand; using PubSub = msg::TendonCommandPubSubType; };
template <> struct Wire<cosim::Topic::setpoint> { using Type = msg::Setpoint; using PubSub = msg::SetpointPubSubType; };
template <> struct Wire<cosim::Topic::model_update> { using Type = msg::ModelUpdate; using PubSub = msg::ModelUpdatePubSubType; };
template <> struct Wire<cosim::Topic::clock> { using Type = msg::Clock; using PubSub = msg::ClockPubSubType; };
template <> struct Wire<cosim::Topic::step_ack> { using Type = msg::StepAck; using PubSub = msg::StepAckPubSubType; };
template <> struct Wire<cosim::Topic::status> { using Type = msg::Status; using PubSub = msg::StatusPubSubType; };

// The wire type of each topic; a sample that does not decode is dropped by Fast DDS (dds/checked_type.hpp).
fdds::TypeSupport make_type(cosim::Topic t) {
  switch (t) {
    case cosim::Topic::robot_state: return fdds::TypeSupport(new Checked<msg::RobotStatePubSubType>());
    case cosim::Topic::pose_measurement: return fdds::TypeSupport(new Checked<msg::PoseMeasurementPubSubType>());
    case cosim::Topic::tendon_command: return fdds::TypeSupport(new Checked<msg::TendonCommandPubSubType>());
    case cosim::Topic::setpoint: return fdds::TypeSupport(new Checked<msg::SetpointPubSubType>());
    case cosim::Topic::model_update: return fdds::TypeSupport(new Checked<msg::ModelUpdatePubSubType>());
    case cosim::Topic::clock: return fdds::TypeSupport(new Checked<msg::ClockPubSubType>());
    case cosim::Topic::step_ack: return fdds::TypeSupport(new Checked<msg::StepAckPubSubType>());
    case cosim::Topic::status: return fdds::TypeSupport(new Checked<msg::StatusPubSubType>());
  }
  throw std::logic_error("unknown topic");
}

// The writers behind the Status samples received (publication handle => whose Status it carried), so that a
// liveliness or matching change of a writer names the participant it belonged to.
class WriterBook {
 public:
  void on_status(const fdds::InstanceHandle_t& writer, const cosim::Status& s) {
    std::lock_guard lock(mutex_);
    book_[writer] = {s.robot_id, s.participant, s.instance, false};
  }
  // The writer is gone (lease expired, or unmatched: `left`) => the handler, once per writer.
  void on_gone(const fdds::InstanceHandle_t& writer, bool left) {
    cosim::Transport::PeerLost p;
    cosim::Transport::LostHandler handler;
    {
      std::lock_guard lock(mutex_);
      const auto it = book_.find(writer);
      if (it == book_.end()) return;
      p = it->second;
      p.left = left;
      book_.erase(it);
      handler = handler_;
    }
    if (handler) handler(p);
  }
  void set_handler(cosim::Transport::LostHandler h) {
    std::lock_guard lock(mutex_);
    handler_ = std::move(h);
  }

 private:
  std::mutex mutex_;
  std::map<fdds::InstanceHandle_t, cosim::Transport::PeerLost> book_;
  cosim::Transport::LostHandler handler_;
};

// Real time: a missed DDS deadline is logged when it happens (the first 3, then at most one a second per
// participant), so that it can be laid beside the late steps and the machine's stalls (wakeup_bench). Called on
// Fast DDS's threads.
class DeadlineLog {
 public:
  void missed(const char* side, cosim::Topic topic, std::int32_t total) {
    if (over_) return;
    std::lock_guard lock(mutex_);
    if (const auto suppressed = log_.should_log(std::chrono::steady_clock::now())) {
      spdlog::warn("DDS deadline missed: {} {} ({} so far on it; {} not logged)", cosim::topic_name(topic), side, total,
                   *suppressed);
    }
  }
  // The run is over: nothing more is logged (nor counted: DdsTransport::end_deadlines).
  void end() { over_ = true; }
  bool over() const { return over_; }

 private:
  std::mutex mutex_;
  cosim::RateLimitedLog log_;
  std::atomic<bool> over_{false};
};

class WriterListener : public fdds::DataWriterListener {
 public:
  WriterListener(cosim::Topic topic, DeadlineLog& log) : topic_(topic), log_(log) {}
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& status) override {
    log_.missed("writer", topic_, status.total_count);
  }

 private:
  cosim::Topic topic_;
  DeadlineLog& log_;
};

// Takes every sample, converts it and hands it on; never throws into Fast DDS. On the Status topic it also
// reports writers that lost their liveliness or were unmatched (WriterBook).
class Listener : public fdds::DataReaderListener {
 public:
  Listener(cosim::Topic topic, cosim::Transport::Handler handler, std::atomic<std::uint64_t>& bad, WriterBook& book,
           DeadlineLog& deadlines)
      : topic_(topic), handler_(std::move(handler)), bad_(bad), book_(book), deadlines_(deadlines) {}

  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& status) override {
    deadlines_.missed("reader", topic_, status.total_count);
  }

  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override {
    spdlog::debug("{} writers: {} alive ({:+}), {} not alive ({:+})", cosim::topic_name(topic_), status.alive_count,
                  status.alive_count_change, status.not_alive_count, status.not_alive_count_change);
    if (topic_ == cosim::Topic::status && status.not_alive_count_change > 0) {
      book_.on_gone(status.last_publication_handle, false);
    }
  }

  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    if (topic_ == cosim::Topic::status && status.current_count_change < 0) {
      book_.on_gone(status.last_publication_handle, true);
    }
  }

  void on_data_available(fdds::DataReader* reader) override {
    switch (topic_) {
      case cosim::Topic::robot_state: return take<cosim::Topic::robot_state>(reader);
      case cosim::Topic::pose_measurement: return take<cosim::Topic::pose_measurement>(reader);
      case cosim::Topic::tendon_command: return take<cosim::Topic::tendon_command>(reader);
      case cosim::Topic::setpoint: return take<cosim::Topic::setpoint>(reader);
      case cosim::Topic::model_update: return take<cosim::Topic::model_update>(reader);
      case cosim::Topic::clock: return take<cosim::Topic::clock>(reader);
      case cosim::Topic::step_ack: return take<cosim::Topic::step_ack>(reader);
      case cosim::Topic::status: return take<cosim::Topic::status>(reader);
    }
  }

 private:
  template <cosim::Topic T>
  void take(fdds::DataReader* reader) {
    typename Wire<T>::Type sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      try {
        auto m = from_idl(sample);
        if constexpr (T == cosim::Topic::status) {
          if (info.instance_state == fdds::ALIVE_INSTANCE_STATE) book_.on_status(info.publication_handle, m);
        }
        handler_(cosim::Message(std::in_place_index<static_cast<std::size_t>(T)>, std::move(m)));
      } catch (const std::exception& e) {
        ++bad_;
        spdlog::warn("ignoring a {} sample: {}", cosim::topic_name(T), e.what());
      }
    }
  }

  cosim::Topic topic_;
  cosim::Transport::Handler handler_;
  std::atomic<std::uint64_t>& bad_;
  WriterBook& book_;
  DeadlineLog& deadlines_;
};

// The calling thread under SCHED_FIFO at `priority`; the threads it starts later inherit it.
void use_fifo(int priority) {
  if (priority < 1 || priority > 99) {
    throw std::runtime_error("--rt-priority = " + std::to_string(priority) + ": must be in 1..99 (0: the default policy)");
  }
  sched_param p{};
  p.sched_priority = priority;
  if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p); e != 0) {
    throw std::runtime_error("--rt-priority = " + std::to_string(priority) + ": cannot run under SCHED_FIFO: " +
                             std::strerror(e) + " (needs root or CAP_SYS_NICE)");
  }
}

std::mutex profiles_mutex;
bool env_profiles_loaded = false;
std::vector<std::string> loaded_files;

class DdsTransport final : public cosim::Transport {
 public:
  explicit DdsTransport(const DomainOptions& options)
      : domain_id_(options.domain_id), robot_filter_(options.robot_filter), discovery_wait_(options.discovery_wait) {
    if (options.domain_id < 0 || options.domain_id > 232) {
      throw std::runtime_error("--domain = " + std::to_string(options.domain_id) + ": must be in 0..232");
    }
    if (robot_filter_.find('\'') != std::string::npos) {
      throw std::runtime_error("robot id \"" + robot_filter_ + "\": must not contain a quote");
    }
    if (options.fifo_priority != 0) use_fifo(options.fifo_priority);
    load_profiles(options.profiles_file);
    // TypeObjects of every softloop type, once per process: announced with the endpoints (generic tools can
    // decode them), and without them Fast DDS 2.9 crashes (SIGSEGV in TypeObjectFactory) on type discovery.
    static std::once_flag types_once;
    std::call_once(types_once, [] { registersoftloopTypes(); });
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos pqos = factory->get_default_participant_qos();
    if (factory->get_participant_qos_from_profile("softloop.participant", pqos) != ReturnCode_t::RETCODE_OK) {
      pqos = default_participant_qos();
    }
    pqos.name(options.participant_name);
    if (!options.security_dir.empty()) {
      security::enable(options.security_dir, pqos);
      refusal_ = " (refused by the DDS Security permissions of --security " + options.security_dir + ")";
    }
    participant_ = factory->create_participant(options.domain_id, pqos);
    if (!participant_) {
      throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(options.domain_id) +
                               (options.security_dir.empty()
                                    ? std::string()
                                    : " (DDS Security refused the identity in " + options.security_dir +
                                          ": see the log above)"));
    }
    if (participant_->register_content_filter_factory(kRobotFilterClass, &RobotFilterFactory::instance()) !=
        ReturnCode_t::RETCODE_OK) {
      close();
      throw std::runtime_error("cannot register the robot filter on domain " + std::to_string(domain_id_));
    }
    // the robot's own partition, so that other robots' endpoints do not even match (dds/robot_filter.hpp)
    const std::string partition = robot_filter_.empty() ? kEveryRobot : robot_partition(robot_filter_);
    fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    pq.partition().push_back(partition.c_str());
    sq.partition().push_back(partition.c_str());
    publisher_ = participant_->create_publisher(pq);
    subscriber_ = participant_->create_subscriber(sq);
    if (!publisher_ || !subscriber_) {
      close();
      throw std::runtime_error("cannot create a DDS publisher/subscriber on domain " + std::to_string(domain_id_));
    }
  }

  ~DdsTransport() override { close(); }

  void advertise(cosim::Topic topic) override {
    const auto i = static_cast<std::size_t>(topic);
    if (writers_[i]) return;
    fdds::DataWriterQos q = default_writer_qos(topic);
    if (publisher_->get_datawriter_qos_from_profile(writer_profile(topic), q) != ReturnCode_t::RETCODE_OK) {
      q = default_writer_qos(topic);
    }
    writer_listeners_[i] = std::make_unique<WriterListener>(topic, deadlines_);
    writers_[i] = publisher_->create_datawriter(topic_for(topic), q, writer_listeners_[i].get(),
                                                fdds::StatusMask::offered_deadline_missed());
    if (!writers_[i]) throw std::runtime_error("cannot create a DataWriter for " + name_of(topic) + refusal_);
    if (topic == cosim::Topic::status && q.liveliness().kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS) {
      start_asserting(writers_[i], q.liveliness().announcement_period);
    }
  }

  void subscribe(cosim::Topic topic, Handler handler) override {
    const auto i = static_cast<std::size_t>(topic);
    if (readers_[i]) throw std::logic_error("subscribed twice to " + name_of(topic));
    fdds::DataReaderQos q = default_reader_qos(topic);
    if (subscriber_->get_datareader_qos_from_profile(reader_profile(topic), q) != ReturnCode_t::RETCODE_OK) {
      q = default_reader_qos(topic);
    }
    listeners_[i] = std::make_unique<Listener>(topic, std::move(handler), bad_, book_, deadlines_);
    readers_[i] = subscriber_->create_datareader(reader_topic(topic), q, listeners_[i].get());
    if (!readers_[i]) throw std::runtime_error("cannot create a DataReader for " + name_of(topic) + refusal_);
  }

  // The listener stays (listeners_[i]): Fast DDS has finished its last callback once delete_datareader returns.
  void unsubscribe(cosim::Topic topic) override {
    const auto i = static_cast<std::size_t>(topic);
    fdds::DataReader* r = readers_[i];
    if (!r) return;
    r->set_listener(nullptr);
    if (subscriber_->delete_datareader(r) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot delete the DataReader of " + name_of(topic));
    }
    readers_[i] = nullptr;
  }

  void publish(const cosim::Message& message) override {
    const auto i = message.index();
    fdds::DataWriter* w = writers_[i];
    if (!w) throw std::logic_error("publish on " + name_of(cosim::topic_of(message)) + " without advertise()");
    const bool ok = std::visit(
        [&](const auto& m) {
          auto sample = to_idl(m);
          return w->write(&sample);
        },
        message);
    if (!ok) throw std::runtime_error("DataWriter::write failed on " + name_of(cosim::topic_of(message)));
  }

  bool flush(std::chrono::milliseconds timeout) override {
    const auto ms = timeout.count();
    const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ms / 1000),
                                           static_cast<std::uint32_t>((ms % 1000) * 1'000'000));
    bool all = true;
    for (auto* w : writers_) {
      if (w && w->wait_for_acknowledgments(d) != ReturnCode_t::RETCODE_OK) all = false;
    }
    return all;
  }

  void on_peer_lost(LostHandler handler) override { book_.set_handler(std::move(handler)); }
  std::chrono::milliseconds discovery_time() const override { return discovery_wait_; }

  void set_deadline(cosim::Topic topic, std::chrono::nanoseconds period) override {
    const auto i = static_cast<std::size_t>(topic);
    if (fdds::DataWriter* w = writers_[i]) {
      fdds::DataWriterQos q = w->get_qos();
      q.deadline().period = duration(period);
      if (w->set_qos(q) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("cannot set the deadline of the DataWriter of " + name_of(topic));
      }
    }
    if (fdds::DataReader* r = readers_[i]) {
      fdds::DataReaderQos q = r->get_qos();
      q.deadline().period = duration(period);
      if (r->set_qos(q) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("cannot set the deadline of the DataReader of " + name_of(topic));
      }
    }
  }

  void end_deadlines() override {
    if (deadlines_.over()) return;
    frozen_misses_ = deadline_misses();
    deadlines_.end();
  }

  std::uint64_t deadline_misses() const override {
    if (deadlines_.over()) return frozen_misses_;
    std::uint64_t n = 0;
    for (auto* w : writers_) {
      fdds::OfferedDeadlineMissedStatus st;
      if (w && w->get_offered_deadline_missed_status(st) == ReturnCode_t::RETCODE_OK) n += st.total_count;
    }
    for (auto* r : readers_) {
      fdds::RequestedDeadlineMissedStatus st;
      if (r && r->get_requested_deadline_missed_status(st) == ReturnCode_t::RETCODE_OK) n += st.total_count;
    }
    return n;
  }

  void close() override {
    if (!participant_) return;
    stop_asserting();
    book_.set_handler(nullptr);
    // Listeners off first: no callback may run once close() returns.
    for (auto* r : readers_) {
      if (r) r->set_listener(nullptr);
    }
    for (auto* w : writers_) {
      if (w) w->set_listener(nullptr);
    }
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
    readers_.fill(nullptr);
    writers_.fill(nullptr);
    if (bad_ > 0) spdlog::warn("{} malformed samples were ignored", bad_.load());
  }

 private:
  static std::string name_of(cosim::Topic t) { return "softloop/" + std::string(cosim::topic_name(t)); }

  fdds::Topic* topic_for(cosim::Topic t) {
    const auto i = static_cast<std::size_t>(t);
    if (topics_[i]) return topics_[i];
    fdds::TypeSupport type = make_type(t);
    // The TypeObject stays announced (softloop-topic and softloop-record decode from it); the XTypes 1.3
    // TypeInformation does not: Cyclone DDS 0.10 rejects endpoints that carry Fast DDS 2.9's, and nothing of
    // softloop uses it (README "Introspection and recording", interoperability).
    type->auto_fill_type_information(false);
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register the DDS type of " + name_of(t));
    }
    topics_[i] = participant_->create_topic(name_of(t), type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!topics_[i]) throw std::runtime_error("cannot create the DDS topic " + name_of(t));
    return topics_[i];
  }

  // The topic a reader of `t` reads: the topic itself, or its content-filtered view on this robot.
  fdds::TopicDescription* reader_topic(cosim::Topic t) {
    fdds::Topic* topic = topic_for(t);
    if (robot_filter_.empty()) return topic;
    // the robot id is 1 to 31 characters without a quote (dds/cli.cpp checks it); dds/robot_filter.hpp
    auto* filtered = participant_->create_contentfilteredtopic(name_of(t) + "/" + robot_filter_, topic,
                                                               kRobotFilterExpression, {"'" + robot_filter_ + "'"},
                                                               kRobotFilterClass);
    if (!filtered) {
      throw std::runtime_error("cannot create the content-filtered topic of " + name_of(t) + " for robot " +
                               robot_filter_);
    }
    return filtered;
  }

  // The Status writer's MANUAL_BY_TOPIC liveliness: asserted every `period` while the process lives.
  void start_asserting(fdds::DataWriter* w, const eprosima::fastrtps::Duration_t& period) {
    const auto every = std::chrono::nanoseconds(period.to_ns());
    asserter_ = std::thread([this, w, every] {
      std::unique_lock lock(assert_mutex_);
      while (!assert_stop_) {
        lock.unlock();
        w->assert_liveliness();
        lock.lock();
        assert_wake_.wait_for(lock, every, [this] { return assert_stop_; });
      }
    });
  }
  void stop_asserting() {
    {
      std::lock_guard lock(assert_mutex_);
      assert_stop_ = true;
    }
    assert_wake_.notify_all();
    if (asserter_.joinable()) asserter_.join();
  }

  int domain_id_;
  std::string robot_filter_;
  std::chrono::milliseconds discovery_wait_;
  std::string refusal_;  // appended to an endpoint creation error when DDS Security is on
  std::thread asserter_;
  std::mutex assert_mutex_;
  std::condition_variable assert_wake_;
  bool assert_stop_ = false;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::array<fdds::Topic*, cosim::kTopicCount> topics_{};
  std::array<fdds::DataWriter*, cosim::kTopicCount> writers_{};
  std::array<fdds::DataReader*, cosim::kTopicCount> readers_{};
  std::array<std::unique_ptr<Listener>, cosim::kTopicCount> listeners_;
  std::array<std::unique_ptr<WriterListener>, cosim::kTopicCount> writer_listeners_;
  std::atomic<std::uint64_t> bad_{0};
  WriterBook book_;
  DeadlineLog deadlines_;
  std::atomic<std::uint64_t> frozen_misses_{0};  // deadline_misses() when end_deadlines() was called
};

}  // namespace

void load_profiles(const std::string& file) {
  std::lock_guard lock(profiles_mutex);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!env_profiles_loaded) {
    // Profiles load lazily in 2.9: without this call FASTRTPS_DEFAULT_PROFILES_FILE is silently ignored.
    if (factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
      const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
      throw std::runtime_error(std::string("FASTRTPS_DEFAULT_PROFILES_FILE = ") + (env ? env : "(unset)") +
                               ": Fast DDS cannot load the XML profiles");
    }
    env_profiles_loaded = true;
  }
  if (file.empty() || std::find(loaded_files.begin(), loaded_files.end(), file) != loaded_files.end()) return;
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(file + ": Fast DDS cannot load this XML profiles file (missing or invalid)");
  }
  loaded_files.push_back(file);
}

std::unique_ptr<cosim::Transport> make_transport(const DomainOptions& options) {
  return std::make_unique<DdsTransport>(options);
}

}  // namespace softloop::dds
