#pragma once
// Plain HTTP request and response structs: the request handlers of `scanmend serve`
// (serve_app.h) read and write these, so they are tested without sockets; http_server.h binds
// them to a real server.

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace scanmend {

struct HttpRequest {
  std::string method = "GET";  ///< "GET", "POST", ... as received
  std::string path = "/";      ///< URL path, without the query string, percent-decoded
  std::multimap<std::string, std::string> query;  ///< decoded query parameters
  std::string body;

  /// The first value of query parameter `name`, or nullptr.
  const std::string* query_value(const std::string& name) const {
    const auto it = query.find(name);
    return it == query.end() ? nullptr : &it->second;
  }
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  ///< besides Content-Type
};

}  // namespace scanmend
