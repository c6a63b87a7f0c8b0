#pragma once
// Telemetry rows as the browser and the CSV export see them.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/live/session/session.h"

namespace set::web {

// {"seq", "episode", "t", "truth": [h, vx, vy, vz], "est": {name: [h, vx, vy, vz]}, "lat_us": {name: µs},
//  "driver", "cmd": [vx, vy, yaw_rate, jump_height], "state", "contacts": [FR, FL, RR, RL],
//  "reset": bool, "resets": n, "rtf", "req"}
nlohmann::json sample_json(const session::TelemetrySample& s, const std::vector<std::string>& estimators);
// One SSE message: "data: {\"samples\": [...]}\n\n" (a single data line).
std::string sse_message(const std::vector<session::TelemetrySample>& rows, const std::vector<std::string>& estimators);
// Header row, then one row per sample.
std::string telemetry_csv(const std::vector<session::TelemetrySample>& rows,
                          const std::vector<std::string>& estimators);

}  // namespace set::web
