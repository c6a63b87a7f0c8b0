// GET /api/attention: SET's last o_t query attention from the live session (shape, each head's
// weights a distribution over the window), and a clear 409 when no SET is loaded.
#include "estimator/set/set_inference.h"
#include "live_server.h"

namespace set::web {

namespace {

using namespace std::chrono_literals;

// A session with truth driving and SET (assets/weights/set-walk.safetensors) watching, no renderer.
struct LiveWithSet {
  std::unique_ptr<session::Session> session;
  std::unique_ptr<Server> server;
  int port = 0;

  LiveWithSet() {
    EngineConfig engine = load_engine_config(project_root());
    PolicyConfig policy = policy_config_for(engine);
    auto factory = [](const std::string& name, const Episode&) -> std::unique_ptr<Estimator> {
      if (name != "set:walk") return nullptr;
      return SetEstimator::load(project_root() / "assets" / "weights" / "set-walk.safetensors", name);
    };
    session = std::make_unique<session::Session>(engine, policy, std::vector<std::string>{"truth", "set:walk"},
                                                 session::SessionOptions{}, factory);
    ServerOptions so;
    so.port = 0;
    so.static_dir = project_root() / "web" / "static";
    so.uplot_dir = project_root() / "node_modules" / "uplot" / "dist";
    server = std::make_unique<Server>(*session, nullptr, so);
    port = server->bind();
    session->start();
    server->start();
  }
  ~LiveWithSet() {
    server->stop();
    session->stop();
  }
};

}  // namespace

TEST(AttentionRoute, GivesEachBlockAndHeadADistributionOverTheContextWindow) {
  LiveWithSet live;
  httplib::Client c("127.0.0.1", live.port);
  c.set_read_timeout(10, 0);
  nlohmann::json j;
  int status = 200;
  test::wait_for(*live.session, [&] {
    auto r = c.Get("/api/attention");
    status = r ? r->status : 0;
    if (status != 200) return true;
    j = nlohmann::json::parse(r->body);
    return j["available"] && j["tokens"].get<int>() == 2 * j["context"].get<int>() - 1;  // the window is full
  }, 30s);
  ASSERT_EQ(status, 200) << j.dump();
  ASSERT_TRUE(j["available"].get<bool>()) << j.dump();
  EXPECT_EQ(j["estimator"], "set:walk");
  const int blocks = j["blocks"], heads = j["heads"], tokens = j["tokens"], H = j["context"];
  EXPECT_GT(blocks, 0);
  EXPECT_GT(heads, 0);
  EXPECT_EQ(tokens, 2 * H - 1);
  ASSERT_EQ(j["labels"].size(), static_cast<size_t>(tokens));
  EXPECT_EQ(j["labels"][0], "o_1");
  EXPECT_EQ(j["labels"][1], "o'_1");
  EXPECT_EQ(j["labels"][tokens - 1], "o_" + std::to_string(H));
  EXPECT_GT(j["time"].get<double>(), 0.0);
  ASSERT_EQ(j["weights"].size(), static_cast<size_t>(blocks));
  for (const auto& block : j["weights"]) {
    ASSERT_EQ(block.size(), static_cast<size_t>(heads));
    for (const auto& head : block) {
      ASSERT_EQ(head.size(), static_cast<size_t>(tokens));
      double sum = 0;
      for (const auto& w : head) {
        EXPECT_GE(w.get<double>(), 0.0);
        sum += w.get<double>();
      }
      EXPECT_NEAR(sum, 1.0, 1e-4);
    }
  }
}

// In review the route answers the attention stored with the reviewed tick.
TEST(AttentionRoute, InReviewGivesTheReviewedTicksAttention) {
  LiveWithSet live;
  httplib::Client c("127.0.0.1", live.port);
  c.set_read_timeout(10, 0);
  auto attention = [&] { return nlohmann::json::parse(c.Get("/api/attention")->body); };
  ASSERT_TRUE(test::wait_for(*live.session, [&] { return live.session->status().scenario_time > 1.5; }, 30s));
  auto review = [&](const std::string& body) {
    auto r = c.Post("/api/review", body, "application/json");
    EXPECT_EQ(r->status, 200) << r->body;
    return nlohmann::json::parse(r->body)["cursor"]["t"].get<double>();
  };
  const double newest = review("{}");
  nlohmann::json a = attention();
  EXPECT_EQ(a["time"].get<double>(), newest);
  const double earlier = review(R"({"step": -25})");
  nlohmann::json b = attention();
  EXPECT_EQ(b["time"].get<double>(), earlier);
  EXPECT_NEAR(newest - earlier, 0.5, 1e-9);
  EXPECT_NE(a["weights"], b["weights"]) << "another tick, another attention";
  EXPECT_EQ(review(R"({"step": 25})"), newest);
  EXPECT_EQ(attention()["weights"], a["weights"]) << "the same tick, the same stored weights";
}

TEST(AttentionRoute, WithoutASetEstimatorAnswers409NamingWhatIsLoaded) {
  test::Live live(false);  // truth, none; "set" has no weights here
  auto c = live.client();
  auto r = c.Get("/api/attention");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409);
  auto j = nlohmann::json::parse(r->body);
  EXPECT_EQ(j["field"], "estimator");
  EXPECT_NE(j["error"].get<std::string>().find("no SET estimator"), std::string::npos) << j.dump();
  EXPECT_NE(j["error"].get<std::string>().find("truth"), std::string::npos) << j.dump();
  // And GET /api lists the route.
  auto api = nlohmann::json::parse(c.Get("/api")->body);
  bool listed = false;
  for (const auto& route : api["routes"]) listed |= route["path"] == "/api/attention";
  EXPECT_TRUE(listed);
}

}  // namespace set::web
