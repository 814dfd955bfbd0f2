#pragma once
// The OpenAPI 3.1 description of the REST API: server/net/openapi.json, compiled in by CMake
// (server/net/openapi_document.cpp.in) and served at GET /api/v1/openapi.json.
#include <string_view>

namespace psplab::net {

/// The document as JSON text.
std::string_view openapi_document();

}  // namespace psplab::net
