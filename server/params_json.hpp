#pragma once
// The parameter schema: every controller kind's parameters (unit, range, default, meaning), the
// robot defaults and the trajectory kinds. `psplab params` prints it; GET /api/v1/schema and the
// WebSocket hello send it.
#include <nlohmann/json.hpp>

namespace psplab {

/// {"controllers": {kind: [{"name", "unit", "min", "max", "min_exclusive", "max_exclusive",
/// "default", "integer", "meaning"}]}, "robot": RobotParams by name, "trajectories": [kinds]}.
nlohmann::json parameter_schema_json();

}  // namespace psplab
