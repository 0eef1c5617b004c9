#pragma once
// Internal to the serve module: the error a handler answers with, and JSON helpers shared by the
// handlers.

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "scanmend/core/point_cloud.h"
#include "scanmend/serve/http_message.h"

namespace scanmend::serve_detail {

/// Thrown by a handler to answer `status` with {"error": message}.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

inline HttpError bad_request(const std::string& message) {
  return {400, message};
}

/// A JSON answer (status 200 unless given).
HttpResponse json_response(const nlohmann::json& j, int status = 200);
/// {"error": message} with `status`.
HttpResponse error_response(int status, const std::string& message);

/// The request body as a JSON object, or a 400.
nlohmann::json parse_object(const std::string& body);

/// [x, y, z] of a 3-vector.
nlohmann::json vec_json(const Vec3f& v);
/// A JSON array of 3 finite numbers as a vector, or a 400 naming `what`.
Vec3f vec_from_json(const nlohmann::json& j, const std::string& what);

/// {"positions": [x, y, z, ...], "colors": [r, g, b, ...] 0–255 or [], "normals": [...] or []}.
nlohmann::json points_json(const PointCloud& points);

/// A colour channel in [0, 1] as the byte the PLY writer stores (rounded, clamped).
unsigned char color_byte(float c);

}  // namespace scanmend::serve_detail
