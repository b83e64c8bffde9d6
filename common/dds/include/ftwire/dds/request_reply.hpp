#pragma once
/// @file Request/reply over two topics, keyed by (client, request_id). The request type must
/// have `request_id()` and `client()` fields; the reply echoes both. With a resend interval the
/// request is sent again (same id) until a reply comes: the server side of that is RequestLog.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"

namespace ftwire::dds {

template <class ReqPST, class RepPST>
class Requester {
 public:
  using Request = typename ReqPST::type;
  using Reply = typename RepPST::type;
  /// Decides whether a reply ends the wait (e.g. a terminal TaskStatus); default: any reply.
  using Accept = std::function<bool(const Reply&)>;

  /// `client` must be unique on the domain (a random suffix is added).
  Requester(std::shared_ptr<Participant> participant, std::string_view request_topic,
            std::string_view reply_topic, std::string client, Role request_role = Role::kReliable)
      : client_(std::move(client) + "-" + std::to_string(std::random_device{}())),
        writer_(participant, request_topic, request_role),
        reader_(participant, reply_topic, Role::kReliable,
                [this](const Reply& r, const SampleMeta&) { on_reply(r); }) {}

  /// Sends `request` (its request_id and client are set here) and waits for an accepted reply.
  /// Returns nothing on timeout. `observer`, if set, sees every reply to this request.
  std::optional<Reply> call(Request request, std::chrono::milliseconds timeout, const Accept& accept = {},
                            const std::function<void(const Reply&)>& observer = {}) {
    const std::uint64_t id = next_id_.fetch_add(1);
    request.request_id(id);
    request.client(client_);
    {
      std::lock_guard lock(mutex_);
      pending_[id] = Pending{accept, observer, std::nullopt};
    }
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(mutex_);
    for (;;) {
      lock.unlock();
      const bool sent = writer_.publish(request);
      lock.lock();
      if (!sent) break;
      auto until = deadline;
      if (resend_.count() > 0) until = std::min(deadline, std::chrono::steady_clock::now() + resend_);
      if (cv_.wait_until(lock, until, [&] { return pending_[id].reply.has_value(); })) break;
      if (std::chrono::steady_clock::now() >= deadline) break;
    }
    auto reply = pending_[id].reply;
    pending_.erase(id);
    return reply;
  }

  /// Sends a request again, with the same id, every `interval` without a reply (0: never). Only
  /// for servers that keep a RequestLog, or whose requests are idempotent.
  void set_resend_interval(std::chrono::milliseconds interval) { resend_ = interval; }

  /// Waits until the request and reply topics are matched with a peer.
  bool wait_for_peer(std::chrono::milliseconds timeout) const {
    return writer_.wait_for_readers(1, timeout) && reader_.wait_for_writers(1, timeout);
  }
  const std::string& client() const { return client_; }

 private:
  struct Pending {
    Accept accept;
    std::function<void(const Reply&)> observer;
    std::optional<Reply> reply;
  };
  void on_reply(const Reply& r) {
    if (r.client() != client_) return;
    std::lock_guard lock(mutex_);
    auto it = pending_.find(r.request_id());
    if (it == pending_.end() || it->second.reply) return;
    if (it->second.observer) it->second.observer(r);
    if (!it->second.accept || it->second.accept(r)) {
      it->second.reply = r;
      cv_.notify_all();
    }
  }

  std::string client_;
  Publisher<ReqPST> writer_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint64_t, Pending> pending_;
  std::atomic<std::uint64_t> next_id_{1};
  std::chrono::milliseconds resend_{0};
  Subscriber<RepPST> reader_;  // last: its callback uses the members above
};

}  // namespace ftwire::dds
