#pragma once
/// @file Typed DDS reader with two ways of consuming: a callback on the middleware's listener
/// thread, or polling (latest sample and a bounded queue of everything received).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ftwire/dds/participant.hpp"

namespace ftwire::dds {

/// Metadata of a received sample.
struct SampleMeta {
  std::int64_t source_stamp_ns = 0;   ///< writer's source timestamp (ns since epoch)
  std::int64_t receive_stamp_ns = 0;  ///< local receive time (ns since epoch)
};

template <class PST>
class Subscriber {
 public:
  using Msg = typename PST::type;
  using Callback = std::function<void(const Msg&, const SampleMeta&)>;

  /// With a callback, every sample goes to it (on the middleware's thread) and nothing is
  /// queued; without, samples are queued (up to queue_capacity, oldest dropped and counted).
  Subscriber(std::shared_ptr<Participant> participant, std::string_view topic_name, Role role,
             Callback callback = {}, const QosOptions& opt = {}, std::size_t queue_capacity = 4096)
      : participant_(std::move(participant)),
        topic_name_(topic_name),
        callback_(std::move(callback)),
        capacity_(queue_capacity),
        listener_(this) {
    eprosima::fastdds::dds::TypeSupport type(new PST());
    auto* topic = participant_->topic(topic_name, type, role);
    if (topic == nullptr) throw std::runtime_error("cannot create topic '" + topic_name_ + "'");
    reader_ = participant_->subscriber()->create_datareader(topic, reader_qos(role, opt), &listener_);
    if (reader_ == nullptr) throw std::runtime_error("cannot create reader on '" + topic_name_ + "'");
  }
  ~Subscriber() {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      participant_->subscriber()->delete_datareader(reader_);
    }
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// The most recent sample, if any.
  std::optional<Msg> latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  /// Removes and returns everything queued (polling mode).
  std::vector<Msg> take_all() {
    std::lock_guard lock(mutex_);
    std::vector<Msg> out(queue_.begin(), queue_.end());
    queue_.clear();
    return out;
  }
  /// Waits until at least `count` samples have been received in total; false on timeout.
  bool wait_for_count(std::uint64_t count, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return received_ >= count; });
  }
  std::uint64_t received() const {
    std::lock_guard lock(mutex_);
    return received_;
  }
  std::uint64_t dropped() const { return dropped_.load(); }
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  bool wait_for_writers(int n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }
  /// Missed-deadline count (command topics).
  std::uint64_t deadlines_missed() const { return deadlines_missed_.load(); }
  /// Writers whose liveliness was lost since start (health topic).
  std::uint64_t liveliness_lost() const { return liveliness_lost_.load(); }

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(Subscriber* owner) : owner_(owner) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override { owner_->drain(reader); }
    void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
      owner_->deadlines_missed_.fetch_add(1);
    }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
      owner_->participant_->report_discovery(
          "reader " + owner_->topic_name_ + ": " + std::to_string(s.current_count) + " writer(s) matched (" +
          (s.current_count_change >= 0 ? "+" : "") + std::to_string(s.current_count_change) + ")");
    }
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
      if (s.not_alive_count_change > 0) owner_->liveliness_lost_.fetch_add(1);
    }

   private:
    Subscriber* owner_;
  };

  void drain(eprosima::fastdds::dds::DataReader* reader) {
    Msg msg;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      SampleMeta meta;
      meta.source_stamp_ns = info.source_timestamp.to_ns();
      meta.receive_stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count();
      if (callback_) callback_(msg, meta);
      {
        std::lock_guard lock(mutex_);
        latest_ = msg;
        if (!callback_) {
          if (queue_.size() >= capacity_) {
            queue_.pop_front();
            dropped_.fetch_add(1);
          }
          queue_.push_back(msg);
        }
        ++received_;
      }
      cv_.notify_all();
    }
  }

  std::shared_ptr<Participant> participant_;
  std::string topic_name_;
  Callback callback_;
  std::size_t capacity_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::optional<Msg> latest_;
  std::deque<Msg> queue_;
  std::uint64_t received_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> deadlines_missed_{0};
  std::atomic<std::uint64_t> liveliness_lost_{0};
};

}  // namespace ftwire::dds
