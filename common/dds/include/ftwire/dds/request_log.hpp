#pragma once
/// @file Server side of at-least-once requests. A Requester with a resend interval sends the same
/// (client, request_id) again while it sees no reply: the request, or the reply, can be lost while
/// DDS discovery between a new client and the server is still going on (a volatile reply written
/// before the client's reader is matched never reaches it). The server runs each request once and
/// answers a repeat from this log, so a resent `step` or `tare` is not run twice.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

namespace ftwire::dds {

template <class Reply>
class RequestLog {
 public:
  /// Remembers the last `capacity` requests (oldest forgotten first).
  explicit RequestLog(std::size_t capacity = 256) : capacity_(capacity == 0 ? 1 : capacity) {}

  /// Returns true when `request` (fields client() and request_id()) is new and must be run; a
  /// repeat of an answered request is answered again on `replies` (anything with publish(Reply)),
  /// a repeat of one still running is dropped (its reply follows).
  template <class Request, class ReplyWriter>
  bool admit(const Request& request, ReplyWriter& replies) {
    std::optional<Reply> again;
    {
      std::lock_guard lock(mutex_);
      Key key{request.client(), request.request_id()};
      auto it = entries_.find(key);
      if (it == entries_.end()) {
        entries_.emplace(key, std::nullopt);
        order_.push_back(std::move(key));
        while (order_.size() > capacity_) {
          entries_.erase(order_.front());
          order_.pop_front();
        }
        return true;
      }
      if (!it->second) return false;
      again = it->second;
    }
    replies.publish(*again);
    return false;
  }

  /// Records the reply sent for a request (matched on client() and request_id()); a reply to a
  /// request that was never admitted is not recorded.
  void record(const Reply& reply) {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(Key{reply.client(), reply.request_id()});
    if (it != entries_.end()) it->second = reply;
  }

 private:
  using Key = std::pair<std::string, std::uint64_t>;
  std::size_t capacity_;
  std::mutex mutex_;
  std::map<Key, std::optional<Reply>> entries_;
  std::deque<Key> order_;
};

}  // namespace ftwire::dds
