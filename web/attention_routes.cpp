// SET's attention over its context window, live: GET /api/attention answers the weights of the
// last o_t query token (the one the estimate is read from) for every block and head, as the
// session copied them at its latest estimator tick.
#include "web/http_error.h"
#include "web/server_context.h"

namespace set::web {

namespace {

// Window of n steps: o_1, o'_1, ..., o'_{n-1}, o_n (2n - 1 tokens; o_n is the current step).
nlohmann::json token_labels(int tokens) {
  nlohmann::json labels = nlohmann::json::array();
  for (int j = 0; j < tokens; ++j) labels.push_back((j % 2 == 0 ? "o_" : "o'_") + std::to_string(j / 2 + 1));
  return labels;
}

void get_attention(ServerContext& ctx, const httplib::Request&, httplib::Response& res) {
  std::optional<session::AttentionReading> reading = ctx.session.attention();
  if (!reading) {
    std::string loaded;
    for (const auto& n : ctx.session.estimator_names()) loaded += (loaded.empty() ? "" : ", ") + n;
    throw HttpError(409, "estimator", "no SET estimator is loaded in this session (loaded: " + loaded + ")");
  }
  const AttentionSnapshot& a = reading->snapshot;
  nlohmann::json weights = nlohmann::json::array();  // (blocks, heads, tokens)
  for (int l = 0; l < a.blocks && a.tokens > 0; ++l) {
    nlohmann::json block = nlohmann::json::array();
    for (int h = 0; h < a.heads; ++h) {
      std::span<const float> row = a.row(l, h);
      block.push_back(std::vector<float>(row.begin(), row.end()));
    }
    weights.push_back(std::move(block));
  }
  json_reply(res, {{"estimator", reading->estimator},
                   {"available", a.tokens > 0},
                   {"blocks", a.blocks},
                   {"heads", a.heads},
                   {"context", a.capacity / 2},
                   {"tokens", a.tokens},
                   {"labels", token_labels(a.tokens)},
                   {"weights", std::move(weights)},
                   {"time", reading->time}});
}

}  // namespace

const std::vector<Route>& attention_routes() {
  static const std::vector<Route> table = {
      {"GET", "/api/attention", get_attention,
       "SET's attention of its last o_t query over the context window, per block and head (409 without a SET)"},
  };
  return table;
}

}  // namespace set::web
