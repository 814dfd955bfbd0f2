#pragma once
// The text and data of a session's events: what an OutItem from the simulation thread becomes
// for clients (event.hpp lists each kind's data).
#include "server/live/event.hpp"
#include "server/live/outbox.hpp"

namespace psplab::live {

/// The event `item` stands for (item.seq ≠ 0), with its one-line description and kind-specific data.
Event describe_event(const OutItem& item);

}  // namespace psplab::live
