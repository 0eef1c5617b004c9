// The one place that includes cpp-httplib (Debian's libcpp-httplib-dev, compiled in
// libcpp-httplib.so: the build passes its configuration macros to this file only).
#include "scanmend/serve/http_server.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <mutex>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

std::string error_body(const std::string& message) {
  return nlohmann::json{{"error", message}}.dump(-1, ' ', false,
                                                 nlohmann::json::error_handler_t::replace);
}

}  // namespace

struct HttpServer::Impl {
  HttpHandler handler;
  HttpServerOptions options;
  httplib::Server server;
  std::mutex mutex;  ///< one request at a time, whatever httplib's thread pool does
  std::atomic<bool> stop_requested{false}, running{false};
  int port = -1;

  void forward(const httplib::Request& req, httplib::Response& res) {
    HttpRequest request;
    request.method = req.method;
    request.path = req.path;
    for (const auto& [key, value] : req.params)
      request.query.emplace(key, value);
    request.body = req.body;
    HttpResponse response;
    try {
      const std::lock_guard lock(mutex);
      response = handler(request);
    } catch (const std::exception& e) {
      response = {500, "application/json", error_body(e.what()), {}};
    } catch (...) {
      response = {500, "application/json", error_body("unknown error"), {}};
    }
    res.status = response.status;
    for (const auto& [key, value] : response.headers)
      res.set_header(key, value);
    res.set_content(response.body, response.content_type);
  }
};

HttpServer::HttpServer(HttpHandler handler, const HttpServerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  SCANMEND_CHECK(handler != nullptr, "HttpServer: no handler");
  // Debian's libcpp-httplib is built with CPPHTTPLIB_SEND_FLAGS 0 (no MSG_NOSIGNAL): a client
  // that hangs up while an answer is written would kill the process with SIGPIPE. Seen: one of
  // two `curl -X POST` requests without a body (answered 400) killed the server before this.
  std::signal(SIGPIPE, SIG_IGN);
  impl_->handler = std::move(handler);
  impl_->options = options;
  httplib::Server& s = impl_->server;
  s.set_payload_max_length(options.max_body_bytes);
  Impl* impl = impl_.get();
  const auto forward = [impl](const httplib::Request& req, httplib::Response& res) {
    impl->forward(req, res);
  };
  // Every method httplib routes goes to the handler, which answers 404 / 405 itself.
  s.Get(".*", forward);
  s.Post(".*", forward);
  s.Put(".*", forward);
  s.Patch(".*", forward);
  s.Delete(".*", forward);
  s.Options(".*", forward);
  s.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string message = "unknown error";
        try {
          if (ep) std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          message = e.what();
        } catch (...) {
        }
        res.status = 500;
        res.set_content(error_body(message), "application/json");
      });
  // Errors httplib answers by itself (413 body too large, 400 unparsable request, ...) get the
  // API's JSON error body too.
  s.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&,
                                                              httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const std::string message = res.status == 413   ? "request body too large"
                                : res.status == 400 ? "malformed HTTP request"
                                                    : "HTTP error " + std::to_string(res.status);
    res.set_content(error_body(message), "application/json");
    return httplib::Server::HandlerResponse::Handled;
  }));
}

HttpServer::~HttpServer() {
  stop();
}

int HttpServer::bind() {
  httplib::Server& s = impl_->server;
  const int port = impl_->options.port;
  if (port == 0) {
    impl_->port = s.bind_to_any_port(kServeHost);
  } else {
    impl_->port = s.bind_to_port(kServeHost, port) ? port : -1;
  }
  if (impl_->port < 0)
    throw ProcessingError("cannot listen on " + std::string(kServeHost) + ":" +
                          std::to_string(port) + " (port in use?)");
  return impl_->port;
}

void HttpServer::run() {
  SCANMEND_CHECK(impl_->port >= 0, "HttpServer::run: call bind() first");
  impl_->running = true;
  if (!impl_->stop_requested) impl_->server.listen_after_bind();
  impl_->running = false;
}

void HttpServer::stop() {
  impl_->stop_requested = true;
  // httplib's stop() does nothing until its loop has started: repeat it until run() returns.
  while (impl_->running) {
    impl_->server.stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace scanmend
