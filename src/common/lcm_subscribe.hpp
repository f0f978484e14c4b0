#pragma once
// Typed LCM subscriptions that survive bad messages. LCM's typed subscribe() decodes with lcm-gen's
// decode(), which throws std::length_error out of lcm.handle() -- ending the process -- for a message
// whose array length is negative, and allocates gigabytes for a huge one (see lcm_decode.hpp).
// CheckedSubscriber decodes with decode_message() instead, and counts and skips what does not decode
// (one warning per channel):
//
//   CheckedSubscriber sub(lcm);
//   sub.subscribe<lidar_t>(channels.lidar, [&](const lidar_t& msg, const std::string& channel) { ... });
//   while (running) lcm.handleTimeout(100);
//
// The subscriber must outlive the loop that calls lcm.handle(); it unsubscribes when destroyed.
#include <cstdint>
#include <functional>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/lcm_decode.hpp"

namespace botlab {

class CheckedSubscriber {
 public:
  explicit CheckedSubscriber(lcm::LCM& lcm) : lcm_(lcm) {
    warn_ = [](const std::string& w) { std::cerr << "warning: " << w << "\n"; };
  }
  ~CheckedSubscriber() {
    for (auto& s : subs_)
      if (s->sub != nullptr) lcm_.unsubscribe(s->sub);
  }
  CheckedSubscriber(const CheckedSubscriber&) = delete;
  CheckedSubscriber& operator=(const CheckedSubscriber&) = delete;

  // fn(msg, channel) for every message on `channel` (an LCM channel regex) that decodes as Msg.
  template <class Msg>
  void subscribe(const std::string& channel, std::function<void(const Msg&, const std::string&)> fn) {
    auto s = std::make_unique<Sub>();
    s->owner = this;
    s->on_bytes = [fn = std::move(fn)](CheckedSubscriber* owner, const void* data, int len, const std::string& ch) {
      Msg msg;
      if (!decode_message(data, len, &msg)) {
        ++owner->dropped_;
        if (owner->warned_.insert(ch).second && owner->warn_)
          owner->warn_("channel " + ch + ": a message that does not decode as " + Msg::getTypeName() +
                       " was skipped (further ones are counted)");
        return;
      }
      fn(msg, ch);
    };
    s->sub = lcm_.subscribeFunction(channel, &CheckedSubscriber::dispatch, s.get());
    subs_.push_back(std::move(s));
  }

  // Messages skipped because they did not decode (wrong type, bad lengths, short).
  int64_t dropped() const { return dropped_; }
  // Where the one warning per channel goes (default: stderr).
  void set_warning_sink(std::function<void(const std::string&)> sink) { warn_ = std::move(sink); }

 private:
  struct Sub {
    CheckedSubscriber* owner = nullptr;
    lcm::Subscription* sub = nullptr;
    std::function<void(CheckedSubscriber*, const void*, int, const std::string&)> on_bytes;
  };
  static void dispatch(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Sub* s) {
    s->on_bytes(s->owner, rbuf->data, static_cast<int>(rbuf->data_size), channel);
  }

  lcm::LCM& lcm_;
  std::vector<std::unique_ptr<Sub>> subs_;
  std::set<std::string> warned_;
  std::function<void(const std::string&)> warn_;
  int64_t dropped_ = 0;
};

}  // namespace botlab
