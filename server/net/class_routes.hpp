#pragma once
// The class's own routes (docs/protocol.md, "Sessions"): GET /api/v1/sessions (the list, the
// lock), POST (a student joining with the class code, a fork, a branch, a scenario, a saved
// session), PATCH {"gains_locked"}, GET and DELETE /sessions/{id}, and GET/POST /api/v1/challenge.
// Each translates the request into a Classroom call; the classroom decides the rights. Beast-free.
#include "server/classroom/classroom.hpp"
#include "server/net/router.hpp"

namespace psplab::net {

/// Adds the class's routes on `classroom` (which outlives the router).
void add_class_routes(Router& router, classroom::Classroom& classroom);

/// The body of POST /api/v1/sessions as a typed request: {"name", "from"?, "class"?}, from a
/// client at `address`. Throws Refused (invalid) naming the member.
classroom::NewSession new_session_request(const nlohmann::json& body, std::string address);
/// The address of `client` ("127.0.0.1:5123", "[::1]:80") without its port.
std::string client_address(std::string_view client);

/// A created session's 201 reply {"id", "name", "token", "url"}, or the refusal's response.
HttpResponse created_response(const std::variant<classroom::Created, classroom::Refusal>& result);

}  // namespace psplab::net
