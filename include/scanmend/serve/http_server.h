#pragma once
// The HTTP server of `scanmend serve`: cpp-httplib bound to 127.0.0.1 only, every request passed
// to one handler (serve_app.h), one request at a time.

#include <cstddef>
#include <functional>
#include <memory>

#include "scanmend/serve/http_message.h"

namespace scanmend {

/// The only address the server listens on: the app is local, no other host may connect.
inline constexpr const char* kServeHost = "127.0.0.1";

using HttpHandler = std::function<HttpResponse(const HttpRequest&)>;

struct HttpServerOptions {
  int port = 8080;  ///< 0: a free port chosen by the system
  /// Larger request bodies are refused (413) before the handler sees them.
  std::size_t max_body_bytes = 64u << 20;
};

/// A local HTTP server. Requests of any method on any path go to the handler, serialized (the
/// handler never runs twice at once). An exception escaping the handler becomes a 500 with a
/// JSON error body; the server keeps running. Constructing one ignores SIGPIPE process-wide (a
/// client hanging up must not kill the server; write errors are reported by the sockets).
class HttpServer {
 public:
  HttpServer(HttpHandler handler, const HttpServerOptions& options = {});
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Binds 127.0.0.1:port. Returns the port bound (the chosen one for port 0). Throws
  /// ProcessingError when the port cannot be bound.
  int bind();
  /// Serves until stop() (blocks). Call after bind().
  void run();
  /// Stops run() from any thread; safe to call before run() starts or more than once.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scanmend
