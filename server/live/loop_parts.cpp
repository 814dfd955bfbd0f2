#include "server/live/loop_parts.hpp"

namespace psplab::live {

using nlohmann::json;

LoopParts::LoopParts(const Scenario& scenario, const json& trajectory, std::size_t sample_capacity,
                     std::size_t outbox_capacity)
    : LoopParts(prepare_start(scenario, trajectory), sample_capacity, outbox_capacity) {}

LoopParts::LoopParts(ScenarioStart start, std::size_t sample_capacity, std::size_t outbox_capacity)
    : outbox(outbox_capacity, counters) {
  std::array<SampleRing*, 1 + kMaxGhosts> ptrs{};
  for (std::size_t k = 0; k < rings.size(); ++k) {
    rings[k] = std::make_unique<SampleRing>(sample_capacity);
    ptrs[k] = rings[k].get();
  }
  core = std::make_unique<LoopCore>(start, ptrs, outbox, status, counters);
}

void LoopParts::apply(Command command) {
  auto p = std::make_unique<PendingCommand>();
  p->command = std::move(command);
  core->apply(std::move(p));
}

std::vector<OutItem> LoopParts::drain() {
  std::vector<OutItem> items;
  OutItem item;
  outbox.flush();
  while (outbox.queue().try_pop(item)) items.push_back(std::move(item));
  return items;
}

}  // namespace psplab::live
