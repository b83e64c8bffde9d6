#pragma once
/// @file Typed DDS writer. `PST` is the fastddsgen PubSubType (e.g. wire_msgs::msg::WireStatePubSubType).
#include <chrono>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "ftwire/dds/participant.hpp"

namespace ftwire::dds {

template <class PST>
class Publisher {
 public:
  using Msg = typename PST::type;

  /// Creates the writer; throws std::runtime_error with a one-line reason on failure.
  Publisher(std::shared_ptr<Participant> participant, std::string_view topic_name, Role role,
            const QosOptions& opt = {})
      : participant_(std::move(participant)), topic_name_(topic_name) {
    eprosima::fastdds::dds::TypeSupport type(new PST());
    auto* topic = participant_->topic(topic_name, type, role);
    if (topic == nullptr) throw std::runtime_error("cannot create topic '" + topic_name_ + "'");
    writer_ = participant_->publisher()->create_datawriter(topic, writer_qos(role, opt));
    if (writer_ == nullptr) throw std::runtime_error("cannot create writer on '" + topic_name_ + "'");
  }
  ~Publisher() {
    if (writer_ != nullptr) participant_->publisher()->delete_datawriter(writer_);
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Publishes one sample; false if the middleware refused it.
  bool publish(const Msg& msg) {
    // DataWriter::write takes a non-const pointer but does not modify the sample.
    return writer_->write(const_cast<Msg*>(&msg));  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  }

  /// Number of matched readers.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  /// Waits until at least n readers are matched; false on timeout.
  bool wait_for_readers(int n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  const std::string& topic_name() const { return topic_name_; }

 private:
  std::shared_ptr<Participant> participant_;
  std::string topic_name_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace ftwire::dds
