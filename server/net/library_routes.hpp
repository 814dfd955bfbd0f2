#pragma once
// /api/v1/library/…: the routes of the class's library (docs/protocol.md, "The library") on
// classroom::Library. Lists, entries and their files are open to everyone; saving, uploading,
// renaming and deleting are the teacher's; loading a run or a rule set into a session is a
// controller change of that session, decided by the classroom as any other. Beast-free.
#include "server/classroom/library.hpp"
#include "server/net/router.hpp"

namespace psplab::net {

/// Adds the library's routes on `library` (which outlives the router).
void add_library_routes(Router& router, classroom::Library& library);

}  // namespace psplab::net
