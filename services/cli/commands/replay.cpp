/// `ftwire replay`: republishes an MCAP recording (`ftwire record --mcap`, or any ROS 2 MCAP file
/// with ftwire's topics and types) on a DDS domain, with the recorded timing scaled by --rate, so
/// shape estimation, identification and learning can be rerun on it (issue #18, item 3).
///
///   ftwire replay FILE [--rate X] [--domain N] [--topic T]... [--wait S]
///
/// Every channel whose topic ftwire records (mcap_topics.hpp; ROS names "/wire/ft" or DDS names
/// "rt/wire/ft") is republished on its DDS topic with its QoS role, in log-time order; WireState
/// samples go out with source "replay" (seq, stamps and values as recorded). --topic (repeatable)
/// keeps only those topics, e.g. the inputs of ftwire-shape without the recorded shapes. Other
/// channels are skipped and named on stderr. The file is read and every message of the chosen
/// channels deserialised before anything is published, so a bad file publishes nothing.
/// Publishing starts once a reader of the first chosen topic is matched (at most --wait s).
///
/// Last stdout line: {"messages":n,"published":{"/wire/ft":n,…},"failed":n,"seconds":x,
/// "recorded_seconds":x,"rate":x,"file":"FILE"}. Exit 0 when done or stopped by SIGINT/SIGTERM,
/// 2 on bad input (missing or malformed file, a channel whose schema is not the topic's type, an
/// undecodable message, --topic not in the file), 1 with "middleware error" when DDS cannot start.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "command_registry.hpp"
#include "commands/mcap_topics.hpp"
#include "commands/wire_options.hpp"
#include "dds_options.hpp"
#include "ftwire/mcap/reader.hpp"
#include "ftwire/text/one_line.hpp"

namespace ftwire::cli {
namespace {

using wire_options::BadInput;

std::atomic<bool> g_stop{false};
void on_stop_signal(int /*sig*/) { g_stop.store(true); }

struct Options {
  DdsOptions dds;
  std::string file;
  double rate = 1.0;
  std::vector<std::string> topics;
  double wait_s = 5.0;
};

int run(const Options& o) {
  if (!(o.rate > 0.0) || o.rate > 1e6) throw BadInput("--rate: must be > 0 (1: recorded speed)");
  if (!(o.wait_s >= 0.0)) throw BadInput("--wait: must be >= 0 s");
  std::string error;
  auto rec = mcap::read_file(o.file, error);
  if (!rec) throw BadInput(error);

  // Chosen channels: known topic, schema the topic's type, cdr.
  std::set<std::string> wanted;
  for (const auto& t : o.topics) wanted.insert(mcap::ros2::dds_topic(t));
  std::map<std::uint16_t, const mcap_topics::Topic*> chosen;
  std::set<std::string> in_file;
  for (const auto& [id, ch] : rec->channels) {
    const std::string dds_name = mcap::ros2::dds_topic(ch.topic);
    in_file.insert(dds_name);
    const auto* topic = mcap_topics::find_topic(dds_name);
    if (!wanted.empty() && wanted.count(dds_name) == 0) continue;
    if (topic == nullptr) {
      if (!wanted.empty())
        throw BadInput("--topic " + text::one_line(ch.topic) + ": not a topic ftwire replays");
      std::cerr << "ftwire replay: skipping channel " << text::one_line(ch.topic)
                << " (not an ftwire topic)\n";
      continue;
    }
    const auto s = rec->schemas.find(ch.schema_id);
    const std::string schema = s == rec->schemas.end() ? "no schema" : s->second.name;
    if (schema != topic->type || ch.message_encoding != mcap::ros2::kMessageEncoding)
      throw BadInput(text::one_line(o.file) + ": channel " + text::one_line(ch.topic) + " holds " +
                     text::one_line(schema) + " as " + text::one_line(ch.message_encoding) + ", expected " +
                     topic->type + " as cdr");
    chosen[id] = topic;
  }
  for (const auto& w : wanted)
    if (in_file.count(w) == 0)
      throw BadInput("--topic " + text::one_line(w) + ": not in " + text::one_line(o.file));
  if (chosen.empty()) throw BadInput(text::one_line(o.file) + ": no channel to replay");

  std::vector<const mcap::Message*> order;
  for (const auto& m : rec->messages)
    if (chosen.count(m.channel_id) != 0) order.push_back(&m);
  std::stable_sort(order.begin(), order.end(),
                   [](const auto* a, const auto* b) { return a->log_time < b->log_time; });

  auto participant = o.dds.make_participant("ftwire-replay");
  std::map<std::uint16_t, std::unique_ptr<mcap_topics::Republisher>> pubs;
  std::map<std::uint16_t, std::string> names;
  for (const auto& [id, topic] : chosen) {
    pubs[id] = topic->republisher(participant);
    names[id] = rec->channels.at(id).topic;
  }
  // Every message deserialises before anything goes out.
  for (const auto* m : order)
    if (!pubs.at(m->channel_id)->check(m->data))
      throw BadInput(text::one_line(o.file) + ": message " + std::to_string(m->sequence) + " of channel " +
                     text::one_line(names.at(m->channel_id)) + " does not deserialise as " +
                     chosen.at(m->channel_id)->type);

  g_stop.store(false);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const auto t_wait = std::chrono::steady_clock::now();
  if (!order.empty()) {
    auto& first = *pubs.at(order.front()->channel_id);
    while (first.matched() == 0 && !g_stop.load() &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wait).count() < o.wait_s)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the other topics' readers match too
  }
  std::fprintf(stderr, "ftwire replay: %zu messages on %zu topics from %s at %gx onto DDS domain %d\n",
               order.size(), pubs.size(), o.file.c_str(), o.rate, o.dds.domain);

  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t t0 = order.empty() ? 0 : order.front()->log_time;
  std::map<std::string, std::uint64_t> published;
  for (const auto& [id, n] : names) published[n] = 0;
  std::uint64_t sent = 0, failed = 0;
  for (const auto* m : order) {
    if (g_stop.load()) break;
    const auto due = start + std::chrono::nanoseconds(
                                 static_cast<std::int64_t>(static_cast<double>(m->log_time - t0) / o.rate));
    std::this_thread::sleep_until(due);
    if (pubs.at(m->channel_id)->publish(m->data)) {
      ++published[names.at(m->channel_id)];
      ++sent;
    } else {
      ++failed;
    }
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last samples leave
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::ordered_json summary = {
      {"messages", sent},
      {"published", published},
      {"failed", failed},
      {"seconds", seconds},
      {"recorded_seconds", order.empty() ? 0.0 : static_cast<double>(order.back()->log_time - t0) * 1e-9},
      {"rate", o.rate},
      {"file", o.file}};
  std::cout << summary.dump() << std::endl;
  std::fprintf(stderr, "ftwire replay: %llu messages published%s\n", static_cast<unsigned long long>(sent),
               g_stop.load() ? " (stopped by a signal)" : "");
  return 0;
}

std::function<int()> setup_replay(CLI::App& app) {
  app.description(
      "Republish an MCAP recording (ftwire record --mcap) on DDS with its timing scaled by --rate; "
      "WireState goes out with source 'replay'");
  auto o = std::make_shared<Options>();
  o->dds.add_to(app);
  app.add_option("file", o->file, "the MCAP file")->required();
  app.add_option("--rate", o->rate, "speed factor (default 1: as recorded; 2: twice as fast)");
  app.add_option("--topic", o->topics, "replay only this topic (repeatable; /wire/ft or rt/wire/ft)");
  app.add_option("--wait", o->wait_s, "seconds to wait for a reader of the first topic (default 5)");
  return [o]() -> int {
    try {
      return run(*o);
    } catch (const BadInput& e) {
      std::cerr << "ftwire replay: " << e.what() << "\n";
      return 2;
    } catch (const std::runtime_error& e) {
      std::cerr << "ftwire replay: " << text::one_line(e.what()) << "\n";
      return 1;
    }
  };
}

}  // namespace

FTWIRE_COMMAND("replay", setup_replay);

}  // namespace ftwire::cli
