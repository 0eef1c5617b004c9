// PLY body reading. Binary vertex elements without lists are parsed column by column over blocks
// of records with a per-property offset table and type-specialised load+convert kernels (memcpy
// and byte swap, no per-value dispatch), which keeps reading well above 200 MB/s. Everything
// else (ascii, records with lists, skipped elements, faces) goes through a checked per-value
// path.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <system_error>

#include <sys/stat.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "byte_reader.h"
#include "ply_header.h"
#include "scanmend/core/error.h"
#include "scanmend/io/clean.h"
#include "scanmend/io/ply.h"

namespace scanmend {
namespace io_detail {
namespace {

/// Where a vertex property's values go.
enum class Sink : std::uint8_t { Position, Normal, Color, Alpha, Field, Skip };

struct VertexTarget {
  int property = 0;  ///< index in the element's properties
  Sink sink = Sink::Skip;
  int component = 0;    ///< x/y/z or r/g/b
  float divisor = 1.f;  ///< 255 for uchar colours, 65535 for ushort ones
  int field = -1;       ///< index in cloud.fields for Sink::Field
};

bool is_color_type(ScalarType t) {
  return t == ScalarType::UInt8 || t == ScalarType::UInt16 || t == ScalarType::Float32 ||
         t == ScalarType::Float64;
}

float color_divisor(ScalarType t) {
  return t == ScalarType::UInt8 ? 255.f : t == ScalarType::UInt16 ? 65535.f : 1.f;
}

/// Decides where every vertex property goes and sizes the cloud's arrays for `n` points.
std::vector<VertexTarget> plan_vertex(const PlyElement& vertex, PointCloud& cloud,
                                      const ByteReader& in, std::vector<std::string>& warnings) {
  static_assert(sizeof(Vec3f) == 3 * sizeof(float), "Vec3f arrays are read as float arrays");
  std::vector<VertexTarget> plan(vertex.properties.size());
  for (std::size_t i = 0; i < plan.size(); ++i)
    plan[i].property = int(i);
  const auto scalar = [&](std::string_view name) {
    const int i = vertex.find(name);
    return i >= 0 && !vertex.properties[i].is_list ? i : -1;
  };

  const char* axes[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    const int i = vertex.find(axes[c]);
    if (i < 0) in.fail(std::string("the vertex element has no '") + axes[c] + "' property");
    const PlyProperty& p = vertex.properties[i];
    if (p.is_list || (p.type != ScalarType::Float32 && p.type != ScalarType::Float64))
      in.fail(std::string("vertex property '") + axes[c] + "' must be float or double, not " +
              (p.is_list ? "a list" : scalar_name(p.type)));
    plan[i].sink = Sink::Position;
    plan[i].component = c;
  }

  const int nx = scalar("nx"), ny = scalar("ny"), nz = scalar("nz");
  if (nx >= 0 && ny >= 0 && nz >= 0) {
    const int idx[3] = {nx, ny, nz};
    for (int c = 0; c < 3; ++c) {
      plan[idx[c]].sink = Sink::Normal;
      plan[idx[c]].component = c;
    }
    cloud.normals.resize(vertex.count);
  }

  // Colour: red green blue, or MeshLab's diffuse_red ... when those are absent.
  int rgb[3] = {scalar("red"), scalar("green"), scalar("blue")};
  int a = scalar("alpha");
  if (rgb[0] < 0 || rgb[1] < 0 || rgb[2] < 0) {
    const int d[3] = {scalar("diffuse_red"), scalar("diffuse_green"), scalar("diffuse_blue")};
    if (d[0] >= 0 && d[1] >= 0 && d[2] >= 0) {
      std::copy(d, d + 3, rgb);
      a = scalar("diffuse_alpha");
    }
  }
  if (rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0) {
    bool types_ok = true;
    for (int c = 0; c < 3; ++c)
      types_ok = types_ok && is_color_type(vertex.properties[rgb[c]].type);
    if (types_ok) {
      for (int c = 0; c < 3; ++c) {
        plan[rgb[c]].sink = Sink::Color;
        plan[rgb[c]].component = c;
        plan[rgb[c]].divisor = color_divisor(vertex.properties[rgb[c]].type);
      }
      cloud.colors.resize(vertex.count);
      if (a >= 0 && is_color_type(vertex.properties[a].type)) {
        plan[a].sink = Sink::Alpha;
        plan[a].divisor = color_divisor(vertex.properties[a].type);
        cloud.alpha.resize(vertex.count);
      }
    } else {
      warnings.push_back(in.name() +
                         ": colour properties are not uchar, ushort or float; kept as fields");
    }
  }

  for (auto& t : plan) {
    const PlyProperty& p = vertex.properties[t.property];
    if (t.sink != Sink::Skip) continue;
    if (p.is_list) {
      warnings.push_back(in.name() + ": vertex list property '" + printable(p.name) + "' skipped");
      continue;
    }
    t.sink = Sink::Field;
    t.field = int(cloud.fields.size());
    cloud.fields.push_back({p.name, p.type, std::vector<double>(vertex.count)});
  }
  cloud.positions.resize(vertex.count);
  return plan;
}

/// Destination of a target: base pointer and stride in elements.
struct FloatDest {
  float* base;
  std::size_t stride;
};

FloatDest float_dest(const VertexTarget& t, PointCloud& cloud) {
  switch (t.sink) {
    case Sink::Position:
      return {reinterpret_cast<float*>(cloud.positions.data()) + t.component, 3};
    case Sink::Normal:
      return {reinterpret_cast<float*>(cloud.normals.data()) + t.component, 3};
    case Sink::Color:
      return {reinterpret_cast<float*>(cloud.colors.data()) + t.component, 3};
    case Sink::Alpha:
      return {cloud.alpha.data(), 1};
    default:
      return {nullptr, 0};
  }
}

/// One value into its destination (the per-value path: ascii and records with lists).
void store(const VertexTarget& t, PointCloud& cloud, std::size_t i, double value) {
  if (t.sink == Sink::Field) {
    cloud.fields[t.field].values[i] = value;
  } else if (t.sink != Sink::Skip) {
    const FloatDest d = float_dest(t, cloud);
    d.base[i * d.stride] = static_cast<float>(value) / t.divisor;
  }
}

// ---- binary kernels -------------------------------------------------------------------------

template <class T, bool Swap, class D>
void convert_column(const std::uint8_t* src, std::size_t src_stride, std::size_t n, D* dst,
                    std::size_t dst_stride, float divisor) {
  if constexpr (std::is_same_v<D, float>) {
    for (std::size_t i = 0; i < n; ++i)
      dst[i * dst_stride] =
          static_cast<float>(load_unaligned<T, Swap>(src + i * src_stride)) / divisor;
  } else {
    for (std::size_t i = 0; i < n; ++i)
      dst[i * dst_stride] = static_cast<double>(load_unaligned<T, Swap>(src + i * src_stride));
  }
}

template <class D>
using Kernel = void (*)(const std::uint8_t*, std::size_t, std::size_t, D*, std::size_t, float);

template <bool Swap, class D>
Kernel<D> kernel_for(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
      return &convert_column<std::int8_t, Swap, D>;
    case ScalarType::UInt8:
      return &convert_column<std::uint8_t, Swap, D>;
    case ScalarType::Int16:
      return &convert_column<std::int16_t, Swap, D>;
    case ScalarType::UInt16:
      return &convert_column<std::uint16_t, Swap, D>;
    case ScalarType::Int32:
      return &convert_column<std::int32_t, Swap, D>;
    case ScalarType::UInt32:
      return &convert_column<std::uint32_t, Swap, D>;
    case ScalarType::Float32:
      return &convert_column<float, Swap, D>;
    case ScalarType::Float64:
      return &convert_column<double, Swap, D>;
  }
  return nullptr;
}

template <class D>
Kernel<D> kernel_for(ScalarType type, bool swap) {
  return swap ? kernel_for<true, D>(type) : kernel_for<false, D>(type);
}

/// Loads one binary scalar of `type` from `p` (bounds already checked) as a double.
double load_scalar(const std::uint8_t* p, ScalarType type, bool swap) {
  const auto load = [&](auto tag) -> double {
    using T = decltype(tag);
    return swap ? load_unaligned<T, true>(p) : load_unaligned<T, false>(p);
  };
  switch (type) {
    case ScalarType::Int8:
      return load(std::int8_t{});
    case ScalarType::UInt8:
      return load(std::uint8_t{});
    case ScalarType::Int16:
      return load(std::int16_t{});
    case ScalarType::UInt16:
      return load(std::uint16_t{});
    case ScalarType::Int32:
      return load(std::int32_t{});
    case ScalarType::UInt32:
      return load(std::uint32_t{});
    case ScalarType::Float32:
      return load(float{});
    case ScalarType::Float64:
      return load(double{});
  }
  return 0;
}

/// Parses an ascii token as `type`, widened to double.
std::errc parse_scalar(std::string_view token, ScalarType type, double& out) {
  const auto parse = [&](auto tag) {
    decltype(tag) v{};
    const std::errc ec = try_parse_number(token, v);
    out = static_cast<double>(v);
    return ec;
  };
  switch (type) {
    case ScalarType::Int8:
      return parse(std::int8_t{});
    case ScalarType::UInt8:
      return parse(std::uint8_t{});
    case ScalarType::Int16:
      return parse(std::int16_t{});
    case ScalarType::UInt16:
      return parse(std::uint16_t{});
    case ScalarType::Int32:
      return parse(std::int32_t{});
    case ScalarType::UInt32:
      return parse(std::uint32_t{});
    case ScalarType::Float32:
      return parse(float{});
    case ScalarType::Float64:
      return parse(double{});
  }
  return std::errc::invalid_argument;
}

// ---- the element reader ---------------------------------------------------------------------

class PlyBodyReader {
 public:
  PlyBodyReader(ByteReader& in, const PlyHeader& header, const ReadOptions& options,
                ReadResult& result)
      : in_(in),
        header_(header),
        options_(options),
        result_(result),
        ascii_(in.rest_as_text()),
        endian_(header.encoding == PlyEncoding::BinaryBigEndian ? Endian::Big : Endian::Little),
        binary_(header.encoding != PlyEncoding::Ascii) {}

  void read_all() {
    const PlyElement* vertex = nullptr;
    for (const auto& e : header_.elements)
      if (e.name == "vertex") vertex = &e;
    if (!vertex) in_.fail("no vertex element in the PLY header");
    if (vertex->count > options_.max_points)
      in_.fail("declares " + std::to_string(vertex->count) + " points, more than the limit of " +
               std::to_string(options_.max_points) + " (max_points)");
    if (vertex->count >= std::uint64_t(std::numeric_limits<Index>::max()))
      in_.fail("declares " + std::to_string(vertex->count) +
               " points, more than 32-bit indices hold");
    check_declared_sizes();
    vertex_count_ = vertex->count;
    result_.diagnostics.declared_points = vertex->count;

    for (const auto& e : header_.elements) {
      if (&e == vertex)
        read_vertices(e);
      else if (e.name == "face" && options_.read_faces && face_list(e) >= 0)
        read_faces(e);
      else
        skip_element(e);
    }
    report_trailing_data();
  }

 private:
  /// Refuses, before anything is allocated, element counts that the remaining bytes cannot hold:
  /// binary records take at least min_binary_record_size() bytes; an ascii record of k
  /// properties at least k tokens of one character plus a separator.
  void check_declared_sizes() {
    std::uint64_t total = 0;
    for (const auto& e : header_.elements) {
      const std::uint64_t per_record =
          binary_ ? e.min_binary_record_size() : 2 * std::uint64_t(e.properties.size());
      std::uint64_t bytes = 0;
      if (!checked_multiply(e.count, per_record, bytes) ||
          __builtin_add_overflow(total, bytes, &total) ||
          total > in_.remaining() + (binary_ ? 0 : 1))
        in_.fail("header declares " + std::to_string(e.count) + " '" + printable(e.name) +
                 "' records but the remaining " + std::to_string(in_.remaining()) +
                 " bytes cannot hold them");
    }
  }

  static int face_list(const PlyElement& e) {
    for (const char* name : {"vertex_indices", "vertex_index"}) {
      const int i = e.find(name);
      if (i >= 0 && e.properties[i].is_list) return i;
    }
    return -1;
  }

  std::string where(const PlyElement& e, std::uint64_t record) const {
    return std::string("'").append(printable(e.name)).append("' record ") + std::to_string(record);
  }

  /// The next scalar of record `record` of `e`, binary or ascii, widened to double. Messages are
  /// built only on failure, so the per-value path stays cheap.
  double value(ScalarType type, const PlyElement& e, std::uint64_t record) {
    if (binary_) {
      const std::size_t size = scalar_size(type);
      if (in_.remaining() < size) in_.skip(size, where(e, record));  // throws "truncated"
      const double v = load_scalar(in_.cursor(), type, needs_swap(endian_));
      in_.skip(size);
      return v;
    }
    std::string_view token;
    if (!next_token(ascii_, token))
      in_.fail("truncated data: ascii body ends inside " + where(e, record));
    double v = 0;
    const std::errc ec = parse_scalar(token, type, v);
    if (ec == std::errc::result_out_of_range)
      in_.fail("number '" + printable(token) + "' out of range for " + scalar_name(type) + " in " +
               where(e, record));
    if (ec != std::errc())
      in_.fail("cannot parse '" + printable(token) + "' as " + scalar_name(type) + " in " +
               where(e, record));
    return v;
  }

  /// Reads a list length and checks it against `cap`.
  std::uint64_t read_list_count(const PlyProperty& p, const PlyElement& e, std::uint64_t record,
                                std::uint64_t cap) {
    const double count = value(p.count_type, e, record);
    if (count < 0)
      in_.fail("negative list length " + std::to_string(std::int64_t(count)) + " in " +
               where(e, record));
    if (count > double(cap))
      in_.fail("list length " + std::to_string(std::uint64_t(count)) + " in " + where(e, record) +
               " exceeds the limit of " + std::to_string(cap));
    return std::uint64_t(count);
  }

  /// Skips one property value (a scalar or a whole list) of record `record`.
  void skip_property(const PlyProperty& p, const PlyElement& e, std::uint64_t record) {
    const std::uint64_t n = p.is_list ? read_list_count(p, e, record, kPlyMaxListLength) : 1;
    if (binary_) {
      if (n * scalar_size(p.type) > in_.remaining())
        in_.skip(n * scalar_size(p.type), where(e, record));  // throws "truncated"
      in_.skip(n * scalar_size(p.type));
    } else {
      for (std::uint64_t k = 0; k < n; ++k)
        value(p.type, e, record);  // parsed, so that garbage is refused even when skipped
    }
  }

  void skip_element(const PlyElement& e) {
    if (e.properties.empty()) return;  // any count of empty records takes no bytes
    if (binary_ && !e.has_lists()) {
      in_.skip(e.count * e.min_binary_record_size(), where(e, 0));  // checked in the header pass
      return;
    }
    for (std::uint64_t r = 0; r < e.count; ++r)
      for (const auto& p : e.properties)
        skip_property(p, e, r);
  }

  void read_vertices(const PlyElement& e) {
    PointCloud& cloud = result_.cloud;
    const std::vector<VertexTarget> plan = plan_vertex(e, cloud, in_, result_.diagnostics.warnings);
    const std::size_t n = static_cast<std::size_t>(e.count);
    if (n == 0) return;  // the cleaning refuses the empty cloud
    ProgressReporter progress(options_.progress, "reading PLY", n);
    if (binary_ && !e.has_lists()) {
      read_fixed_vertices(e, plan, progress);
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        for (const auto& t : plan) {
          const PlyProperty& p = e.properties[t.property];
          if (p.is_list) {
            skip_property(p, e, i);
            continue;
          }
          store(t, cloud, i, value(p.type, e, i));
        }
        progress.step(i);
      }
    }
    clamp_float_colors(e, plan);
    progress.finish();
  }

  void read_fixed_vertices(const PlyElement& e, const std::vector<VertexTarget>& plan,
                           ProgressReporter& progress) {
    PointCloud& cloud = result_.cloud;
    const std::size_t n = static_cast<std::size_t>(e.count);
    const std::size_t stride = static_cast<std::size_t>(e.min_binary_record_size());
    const std::uint8_t* base = in_.take(std::uint64_t(n) * stride, where(e, 0)).data();
    const bool swap = needs_swap(endian_);

    struct Column {
      std::size_t offset;
      Kernel<float> to_float = nullptr;
      Kernel<double> to_double = nullptr;
      FloatDest fdest{nullptr, 0};
      double* ddest = nullptr;
      float divisor = 1.f;
    };
    std::vector<Column> columns;
    std::size_t offset = 0;
    for (const auto& t : plan) {
      const PlyProperty& p = e.properties[t.property];
      Column c{offset};
      offset += scalar_size(p.type);
      if (t.sink == Sink::Skip) continue;
      c.divisor = t.divisor;
      if (t.sink == Sink::Field) {
        c.to_double = kernel_for<double>(p.type, swap);
        c.ddest = cloud.fields[t.field].values.data();
      } else {
        c.to_float = kernel_for<float>(p.type, swap);
        c.fdest = float_dest(t, cloud);
      }
      columns.push_back(c);
    }
    // Blocks of records small enough to stay in cache while each column passes over them.
    constexpr std::size_t kBlock = 4096;
    const std::ptrdiff_t blocks = std::ptrdiff_t((n + kBlock - 1) / kBlock);
    // Blocks write disjoint ranges, so the result is the same whatever the thread count. The
    // pragma takes effect when the io module is built with OpenMP.
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (n > 200'000)
#endif
    for (std::ptrdiff_t block = 0; block < blocks; ++block) {
      const std::size_t b = std::size_t(block) * kBlock;
      const std::size_t m = std::min(kBlock, n - b);
      const std::uint8_t* src = base + b * stride;
      for (const auto& c : columns) {
        if (c.to_float)
          c.to_float(src + c.offset, stride, m, c.fdest.base + b * c.fdest.stride, c.fdest.stride,
                     c.divisor);
        else
          c.to_double(src + c.offset, stride, m, c.ddest + b, 1, 1.f);
      }
#ifdef _OPENMP
      if (omp_get_thread_num() == 0) progress.step(b);
#else
      progress.step(b);
#endif
    }
  }

  /// Float colours are documented as [0, 1]; out-of-range or NaN values are clamped (counted).
  void clamp_float_colors(const PlyElement& e, const std::vector<VertexTarget>& plan) {
    std::uint64_t clamped = 0;
    for (const auto& t : plan) {
      if ((t.sink != Sink::Color && t.sink != Sink::Alpha) || t.divisor != 1.f) continue;
      const FloatDest d = float_dest(t, result_.cloud);
      for (std::size_t i = 0; i < e.count; ++i) {
        float& v = d.base[i * d.stride];
        if (!(v >= 0.f && v <= 1.f)) {
          v = v > 1.f ? 1.f : 0.f;
          ++clamped;
        }
      }
    }
    if (clamped)
      result_.diagnostics.warnings.push_back(in_.name() + ": clamped " + std::to_string(clamped) +
                                             " float colour values outside [0, 1]");
  }

  void read_faces(const PlyElement& e) {
    const int list = face_list(e);
    const PlyProperty& lp = e.properties[list];
    if (lp.type == ScalarType::Float32 || lp.type == ScalarType::Float64)
      in_.fail("face property '" + lp.name + "' must be a list of integers, not " +
               scalar_name(lp.type));
    auto& triangles = result_.cloud.triangles;
    triangles.reserve(static_cast<std::size_t>(e.count));  // count checked against the bytes
    std::vector<Index> corners;
    std::uint64_t short_faces = 0;
    for (std::uint64_t r = 0; r < e.count; ++r) {
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (int(k) != list) {
          skip_property(p, e, r);
          continue;
        }
        const std::uint64_t n = read_list_count(p, e, r, kPlyMaxFaceCorners);
        corners.resize(n);
        for (std::uint64_t c = 0; c < n; ++c) {
          const double v = value(p.type, e, r);
          if (v < 0 || v >= double(vertex_count_))
            in_.fail("face " + std::to_string(r) + " refers to vertex " +
                     std::to_string(std::int64_t(v)) + " but the file has " +
                     std::to_string(vertex_count_) + " vertices");
          corners[c] = static_cast<Index>(v);
        }
        if (n < 3) {
          ++short_faces;
          continue;
        }
        for (std::uint64_t c = 1; c + 1 < n; ++c)  // fan triangulation
          triangles.push_back({corners[0], corners[c], corners[c + 1]});
      }
    }
    if (short_faces) {
      result_.diagnostics.dropped_faces += short_faces;
      result_.diagnostics.warnings.push_back(in_.name() + ": dropped " +
                                             std::to_string(short_faces) +
                                             " faces with fewer than 3 corners");
    }
  }

  void report_trailing_data() {
    std::size_t extra = 0;
    if (binary_) {
      extra = in_.remaining();
    } else {
      std::string_view token;
      std::string_view rest = ascii_;
      if (next_token(rest, token)) extra = ascii_.size();
    }
    if (extra)
      result_.diagnostics.warnings.push_back(in_.name() + ": ignored " + std::to_string(extra) +
                                             " bytes after the last element");
  }

  ByteReader& in_;
  const PlyHeader& header_;
  const ReadOptions& options_;
  ReadResult& result_;
  std::string_view ascii_;  ///< unread ascii body
  Endian endian_;
  bool binary_;
  std::uint64_t vertex_count_ = 0;
};

}  // namespace
}  // namespace io_detail

ReadResult read_ply_from_memory(std::span<const std::uint8_t> bytes, const std::string& name,
                                const ReadOptions& options) {
  using namespace io_detail;
  ByteReader in(bytes, name);
  const PlyHeader header = parse_ply_header(in);
  ReadResult result;
  result.diagnostics.format = std::string("ply ") + ply_encoding_name(header.encoding);
  result.diagnostics.comments = header.comments;
  PlyBodyReader(in, header, options, result).read_all();
  clean_point_cloud(result, options, name);
  return result;
}

ReadResult read_ply(const std::filesystem::path& path, const ReadOptions& options) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw InputError(name + ": no such file");
  if (std::filesystem::is_directory(status)) throw InputError(name + ": is a directory");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(name.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) throw InputError(name + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st {};
  if (fstat(fileno(file.get()), &st) != 0 || st.st_size < 0)
    throw InputError(name + ": cannot read its size (" + std::strerror(errno) + ")");
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  if (size == 0) throw InputError(name + ": empty file");
  // One read of the whole file into an uninitialised buffer: no zero fill, no iostreams.
  std::unique_ptr<std::uint8_t[]> buffer(new std::uint8_t[size]);
  if (std::fread(buffer.get(), 1, size, file.get()) != size)
    throw InputError(name + ": cannot read the whole file (" + std::strerror(errno) + ")");
  return read_ply_from_memory({buffer.get(), size}, name, options);
}

}  // namespace scanmend
