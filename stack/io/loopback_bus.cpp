#include "stack/io/loopback_bus.h"

#include <algorithm>
#include <queue>
#include <random>
#include <stdexcept>
#include <vector>

#include "stack/core/rng.h"
#include "stack/core/yaml_params.h"

namespace copilot::bus {

void load(ParamReader& r, LoopbackFaults& f) {
  r.field("latency_s", f.latency_s);
  r.field("jitter_s", f.jitter_s);
  r.field("drop_probability", f.drop_probability);
  r.field("corrupt_probability", f.corrupt_probability);
  r.ensure(f.latency_s >= 0.0, "latency_s", "must be >= 0");
  r.ensure(f.jitter_s >= 0.0, "jitter_s", "must be >= 0");
  r.ensure(f.drop_probability >= 0.0 && f.drop_probability <= 1.0, "drop_probability", "must be in [0, 1]");
  r.ensure(f.corrupt_probability >= 0.0 && f.corrupt_probability <= 1.0, "corrupt_probability",
           "must be in [0, 1]");
}

void validate(const LoopbackFaults& f) {
  const auto check = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("loopback bus faults: ") + what);
  };
  check(f.latency_s >= 0.0, "latency_s must be >= 0");
  check(f.jitter_s >= 0.0, "jitter_s must be >= 0");
  check(f.drop_probability >= 0.0 && f.drop_probability <= 1.0, "drop_probability must be in [0, 1]");
  check(f.corrupt_probability >= 0.0 && f.corrupt_probability <= 1.0, "corrupt_probability must be in [0, 1]");
}

namespace {

struct Pending {
  double due_s;
  std::uint64_t seq;  // global send order breaks ties, so delivery is deterministic
  can_frame frame;
  bool operator>(const Pending& o) const { return due_s > o.due_s || (due_s == o.due_s && seq > o.seq); }
};

struct Inbox {
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> queue;
};

}  // namespace

struct LoopbackHub::State {
  double now_s{0.0};
  std::uint64_t seed;
  std::uint64_t seq{0};
  std::vector<std::shared_ptr<Inbox>> inboxes;
  LoopbackStats stats;
};

namespace {

class LoopbackNode final : public CanBus {
 public:
  LoopbackNode(std::shared_ptr<LoopbackHub::State> hub, std::string node, const LoopbackFaults& faults)
      : hub_(std::move(hub)),
        node_(std::move(node)),
        faults_(faults),
        rng_(rng_for(hub_->seed, "bus.loopback." + node_)),
        inbox_(std::make_shared<Inbox>()) {
    hub_->inboxes.push_back(inbox_);
  }
  ~LoopbackNode() override {
    auto& v = hub_->inboxes;
    v.erase(std::remove(v.begin(), v.end(), inbox_), v.end());
  }
  LoopbackNode(const LoopbackNode&) = delete;
  LoopbackNode& operator=(const LoopbackNode&) = delete;

  bool send(const can_frame& frame) override {
    auto& h = *hub_;
    ++h.stats.sent;
    // Draw every random number for every frame, so that turning one fault on
    // does not shift the others' streams.
    const double u_drop = unit_(rng_);
    const double u_corrupt = unit_(rng_);
    const double u_jitter = unit_(rng_);
    const std::uint64_t bit_pick = rng_();
    if (u_drop < faults_.drop_probability) {
      ++h.stats.dropped;
      return true;  // lost on the wire: the sender cannot tell
    }
    can_frame f = frame;
    if (u_corrupt < faults_.corrupt_probability && f.len > 0) {
      const std::uint64_t bit = bit_pick % (8u * f.len);
      f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
      ++h.stats.corrupted;
    }
    const double due = std::max(h.now_s + faults_.latency_s + u_jitter * faults_.jitter_s, last_due_s_);
    last_due_s_ = due;
    const std::uint64_t seq = h.seq++;
    for (const auto& inbox : h.inboxes) {
      if (inbox != inbox_) inbox->queue.push({due, seq, f});
    }
    return true;
  }

  std::optional<TimedFrame> receive(double /*timeout_s: lockstep, never waits*/) override {
    auto& q = inbox_->queue;
    if (q.empty() || q.top().due_s > hub_->now_s) return std::nullopt;
    TimedFrame out{q.top().frame, q.top().due_s};
    q.pop();
    ++hub_->stats.delivered;
    return out;
  }

  double now_s() const override { return hub_->now_s; }
  std::string name() const override { return "loopback:" + node_; }

 private:
  std::shared_ptr<LoopbackHub::State> hub_;
  std::string node_;
  LoopbackFaults faults_;
  Rng rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::shared_ptr<Inbox> inbox_;
  double last_due_s_{0.0};
};

}  // namespace

LoopbackHub::LoopbackHub(std::uint64_t seed) : state_(std::make_shared<State>()) { state_->seed = seed; }
LoopbackHub::~LoopbackHub() = default;

std::unique_ptr<CanBus> LoopbackHub::connect(const std::string& node_name, const LoopbackFaults& faults) {
  validate(faults);
  return std::make_unique<LoopbackNode>(state_, node_name, faults);
}

void LoopbackHub::advance_to(double t_s) { state_->now_s = std::max(state_->now_s, t_s); }
double LoopbackHub::now_s() const { return state_->now_s; }
LoopbackStats LoopbackHub::stats() const { return state_->stats; }

}  // namespace copilot::bus
