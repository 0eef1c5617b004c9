// The real server (http_server.h) on a free port of 127.0.0.1, driven by cpp-httplib's client:
// one request through the whole stack, the body limit, and stop().
#include "scanmend/serve/http_server.h"

#include <thread>

#include "serve_fixture.h"

// After Eigen: httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace scanmend {
namespace {

TEST(HttpServer, ServesTheAppOnLoopbackAndStops) {
  auto app = test::make_sample_app();
  HttpServer server([&](const HttpRequest& r) { return app->handle(r); },
                    HttpServerOptions{.port = 0, .max_body_bytes = 4096});
  const int port = server.bind();
  ASSERT_GT(port, 0);
  std::thread runner([&] { server.run(); });

  httplib::Client client(kServeHost, port);
  const auto state = client.Get("/api/state");
  ASSERT_TRUE(state) << "no answer";
  EXPECT_EQ(state->status, 200);
  EXPECT_EQ(state->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(nlohmann::json::parse(state->body)["can_undo"], false);

  const auto points = client.Get("/api/points?budget=1000");
  ASSERT_TRUE(points);
  EXPECT_EQ(points->get_header_value("X-Point-Count"), "1000");
  EXPECT_EQ(points->body.size(), 1000u * 31);

  const auto missing = client.Get("/api/none");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);

  // Bodies over the limit are refused before the handler, with a JSON error.
  const auto big = client.Post("/api/apply", std::string(10000, ' '), "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_TRUE(nlohmann::json::parse(big->body).contains("error"));

  server.stop();
  runner.join();
  EXPECT_FALSE(client.Get("/api/state"));  // nobody listens any more
}

TEST(HttpServer, StopBeforeRunReturnsAtOnce) {
  HttpServer server([](const HttpRequest&) { return HttpResponse{}; });
  server.stop();
  HttpServer other([](const HttpRequest&) { return HttpResponse{}; }, {.port = 0});
  other.bind();
  other.stop();
  other.run();  // returns: stop came first
  SUCCEED();
}

}  // namespace
}  // namespace scanmend
