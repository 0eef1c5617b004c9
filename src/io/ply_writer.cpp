#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "byte_reader.h"
#include "scanmend/core/error.h"
#include "scanmend/io/atomic_file.h"
#include "scanmend/io/ply.h"

namespace scanmend {
namespace {

using io_detail::byte_swap;

std::uint8_t unit_to_byte(float v) {
  if (!(v > 0.f)) return 0;  // also NaN
  if (v >= 1.f) return 255;
  return static_cast<std::uint8_t>(std::lround(v * 255.f));
}

/// A field value in integer type T: rounded to nearest, clamped, NaN as 0.
template <class T>
T to_integer(double v) {
  if (std::isnan(v)) return 0;
  const double r = std::nearbyint(v);
  if (r <= double(std::numeric_limits<T>::min())) return std::numeric_limits<T>::min();
  if (r >= double(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  return static_cast<T>(r);
}

/// Stores binary values in the chosen byte order into a buffer sized in advance.
class BinarySink {
 public:
  BinarySink(std::uint8_t* out, bool swap) : out_(out), swap_(swap) {}
  template <class T>
  void put(T v) {
    if (swap_) v = byte_swap(v);
    std::memcpy(out_, &v, sizeof(T));
    out_ += sizeof(T);
  }
  const std::uint8_t* end() const { return out_; }

 private:
  std::uint8_t* out_;
  bool swap_;
};

/// Appends ascii values separated by blanks, shortest round-trip form for floats.
class AsciiSink {
 public:
  explicit AsciiSink(std::vector<std::uint8_t>& out) : out_(out) {}
  template <class T>
  void put(T v) {
    char buffer[64];
    const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
    if (!first_) out_.push_back(' ');
    first_ = false;
    out_.insert(out_.end(), buffer, r.ptr);
  }
  void end_line() {
    out_.push_back('\n');
    first_ = true;
  }

 private:
  std::vector<std::uint8_t>& out_;
  bool first_ = true;
};

template <class Sink>
void put_field_value(Sink& sink, ScalarType type, double v) {
  switch (type) {
    case ScalarType::Int8:
      // Through int so that the ascii sink prints a number, not a character.
      if constexpr (std::is_same_v<Sink, AsciiSink>)
        sink.put(int(to_integer<std::int8_t>(v)));
      else
        sink.put(to_integer<std::int8_t>(v));
      break;
    case ScalarType::UInt8:
      if constexpr (std::is_same_v<Sink, AsciiSink>)
        sink.put(unsigned(to_integer<std::uint8_t>(v)));
      else
        sink.put(to_integer<std::uint8_t>(v));
      break;
    case ScalarType::Int16:
      sink.put(to_integer<std::int16_t>(v));
      break;
    case ScalarType::UInt16:
      sink.put(to_integer<std::uint16_t>(v));
      break;
    case ScalarType::Int32:
      sink.put(to_integer<std::int32_t>(v));
      break;
    case ScalarType::UInt32:
      sink.put(to_integer<std::uint32_t>(v));
      break;
    case ScalarType::Float32:
      sink.put(static_cast<float>(v));
      break;
    case ScalarType::Float64:
      sink.put(v);
      break;
  }
}

template <class Sink>
void put_byte(Sink& sink, std::uint8_t v) {
  if constexpr (std::is_same_v<Sink, AsciiSink>)
    sink.put(unsigned(v));
  else
    sink.put(v);
}

template <class Sink>
void write_body(Sink& sink, const PointCloud& cloud, bool normals, bool colors, bool alpha,
                const std::vector<const ScalarField*>& fields, bool faces) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      sink.put(cloud.positions[i][c]);
    if (normals)
      for (int c = 0; c < 3; ++c)
        sink.put(cloud.normals[i][c]);
    if (colors)
      for (int c = 0; c < 3; ++c)
        put_byte(sink, unit_to_byte(cloud.colors[i][c]));
    if (alpha) put_byte(sink, unit_to_byte(cloud.alpha[i]));
    for (const ScalarField* f : fields)
      put_field_value(sink, f->type, f->values[i]);
    if constexpr (std::is_same_v<Sink, AsciiSink>) sink.end_line();
  }
  if (!faces) return;
  for (const auto& t : cloud.triangles) {
    put_byte(sink, 3);
    for (Index v : t)
      sink.put(static_cast<std::int32_t>(v));
    if constexpr (std::is_same_v<Sink, AsciiSink>) sink.end_line();
  }
}

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u >= 0x7f) return false;
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_ply(const PointCloud& cloud, const PlyWriteOptions& options) {
  cloud.validate();
  SCANMEND_CHECK(cloud.size() <= std::size_t(std::numeric_limits<std::int32_t>::max()),
                 "encode_ply: face indices are written as int");
  const bool normals = options.write_normals && cloud.has_normals();
  const bool colors = options.write_colors && cloud.has_colors();
  const bool alpha = colors && cloud.has_alpha();
  const bool faces = options.write_faces && !cloud.triangles.empty();

  std::vector<std::string> names = {"x", "y", "z"};
  if (normals) names.insert(names.end(), {"nx", "ny", "nz"});
  if (colors) names.insert(names.end(), {"red", "green", "blue"});
  if (alpha) names.push_back("alpha");
  std::vector<const ScalarField*> fields;
  if (options.write_fields) {
    for (const auto& f : cloud.fields) {
      SCANMEND_CHECK(valid_name(f.name), "encode_ply: field name '" + f.name +
                                             "' is empty or has blanks or non-ASCII bytes");
      SCANMEND_CHECK(std::find(names.begin(), names.end(), f.name) == names.end(),
                     "encode_ply: field '" + f.name + "' repeats a property already written");
      names.push_back(f.name);
      fields.push_back(&f);
    }
  }

  std::string header = "ply\nformat ";
  header += options.format == PlyFormat::Ascii             ? "ascii"
            : options.format == PlyFormat::BinaryBigEndian ? "binary_big_endian"
                                                           : "binary_little_endian";
  header += " 1.0\n";
  for (std::string comment : options.comments) {
    std::replace(comment.begin(), comment.end(), '\n', ' ');
    std::replace(comment.begin(), comment.end(), '\r', ' ');
    header += "comment " + comment + "\n";
  }
  header += "element vertex " + std::to_string(cloud.size()) + "\n";
  for (const char* n : {"x", "y", "z"})
    header += std::string("property float ") + n + "\n";
  if (normals)
    for (const char* n : {"nx", "ny", "nz"})
      header += std::string("property float ") + n + "\n";
  if (colors)
    for (const char* n : {"red", "green", "blue"})
      header += std::string("property uchar ") + n + "\n";
  if (alpha) header += "property uchar alpha\n";
  std::size_t record = 12 + (normals ? 12 : 0) + (colors ? 3 : 0) + (alpha ? 1 : 0);
  for (const ScalarField* f : fields) {
    header += std::string("property ") + scalar_name(f->type) + " " + f->name + "\n";
    record += scalar_size(f->type);
  }
  if (faces) {
    header += "element face " + std::to_string(cloud.triangles.size()) + "\n";
    header += "property list uchar int vertex_indices\n";
  }
  header += "end_header\n";

  std::vector<std::uint8_t> out(header.begin(), header.end());
  if (options.format == PlyFormat::Ascii) {
    out.reserve(out.size() + cloud.size() * 16 * names.size() + cloud.triangles.size() * 40);
    AsciiSink sink(out);
    write_body(sink, cloud, normals, colors, alpha, fields, faces);
  } else {
    const std::size_t head = out.size();
    out.resize(head + cloud.size() * record + (faces ? cloud.triangles.size() * 13 : 0));
    const bool swap = io_detail::needs_swap(options.format == PlyFormat::BinaryBigEndian
                                                ? io_detail::Endian::Big
                                                : io_detail::Endian::Little);
    BinarySink sink(out.data() + head, swap);
    write_body(sink, cloud, normals, colors, alpha, fields, faces);
    SCANMEND_CHECK(sink.end() == out.data() + out.size(), "encode_ply: record size mismatch");
  }
  return out;
}

void write_ply(const std::filesystem::path& path, const PointCloud& cloud,
               const PlyWriteOptions& options) {
  write_file_atomically(path, encode_ply(cloud, options));
}

}  // namespace scanmend
