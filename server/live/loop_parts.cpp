#include "server/live/loop_parts.hpp"

namespace psplab::live {

using nlohmann::json;

LoopParts::LoopParts(const Scenario& scenario, const json& trajectory, std::size_t sample_capacity,
                     std::size_t outbox_capacity)
    : LoopParts(prepare_start(scenario, trajectory), sample_capacity, outbox_capacity) {}

LoopParts::LoopParts(ScenarioStart start, std::size_t sample_capacity, std::size_t outbox_capacity,
                     std::string export_name, std::size_t ghost_sample_capacity)
    : outbox(outbox_capacity, counters) {
  std::array<SampleRing*, 1 + kMaxGhosts> ptrs{};
  for (std::size_t k = 0; k < rings.size(); ++k) {
    rings[k] =
        std::make_unique<SampleRing>(k == 0 || ghost_sample_capacity == 0 ? sample_capacity : ghost_sample_capacity);
    ptrs[k] = rings[k].get();
  }
  core = std::make_unique<LoopCore>(start, ptrs, outbox, status, counters);
  LoopSnapshot first;
  core->snapshot(first);
  book = std::make_unique<SessionBook>(start, first, rule_sets(core->main()), std::move(export_name));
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
  while (outbox.queue().try_pop(item)) {
    book->take(item);
    items.push_back(std::move(item));
  }
  return items;
}

}  // namespace psplab::live
