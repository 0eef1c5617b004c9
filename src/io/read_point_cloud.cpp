#include "scanmend/io/read_point_cloud.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "scanmend/io/obj.h"
#include "scanmend/io/off.h"
#include "scanmend/io/pcd.h"
#include "scanmend/io/ply.h"
#include "scanmend/io/xyz.h"
#include "text_scan.h"

namespace scanmend {
namespace {

enum class Format { Ply, Pcd, Off, Obj, Xyz, Unknown };

bool is_off_keyword(std::string_view word) {
  // [ST][C][N][4][n]OFF: the reader refuses the variants it does not support with a clear
  // message, so every spelling is recognised here.
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return false;
  std::string_view prefix = word.substr(0, word.size() - 3);
  for (std::string_view part : {"ST", "C", "N", "4", "n"})
    if (prefix.starts_with(part)) prefix.remove_prefix(part.size());
  return prefix.empty();
}

// The format named by the first bytes of the file: "ply", a PCD header line, or an OFF keyword
// on the first line that is not a comment.
Format sniff_content(std::span<const std::uint8_t> bytes) {
  std::string_view text(reinterpret_cast<const char*>(bytes.data()),
                        std::min<std::size_t>(bytes.size(), 4096));
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  if (text.starts_with("ply") &&
      (text.size() == 3 || text[3] == '\n' || text[3] == '\r' || text[3] == ' '))
    return Format::Ply;
  for (int lines = 0; lines < 64 && !text.empty(); ++lines) {
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    std::string_view token;
    std::string_view rest = line;
    if (!io_detail::next_token(rest, token)) continue;  // blank line
    if (token.starts_with("#")) {
      if (line.starts_with("# .PCD")) return Format::Pcd;
      continue;
    }
    if (token == "VERSION" || token == "FIELDS") return Format::Pcd;
    if (is_off_keyword(token)) return Format::Off;
    break;
  }
  return Format::Unknown;
}

Format format_from_extension(const std::string& name) {
  std::string ext = std::filesystem::path(name).extension().string();
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (ext == ".ply") return Format::Ply;
  if (ext == ".pcd") return Format::Pcd;
  if (ext == ".off") return Format::Off;
  if (ext == ".obj") return Format::Obj;
  if (ext == ".xyz" || ext == ".txt" || ext == ".pts" || ext == ".csv" || ext == ".xyzn" ||
      ext == ".xyzrgb" || ext == ".asc")
    return Format::Xyz;
  return Format::Unknown;
}

Format choose_format(std::span<const std::uint8_t> head, const std::string& name) {
  const Format by_content = sniff_content(head);
  if (by_content != Format::Unknown) return by_content;
  const Format by_extension = format_from_extension(name);
  if (by_extension != Format::Unknown) return by_extension;
  throw InputError(name +
                   ": unknown format (no PLY, PCD or OFF header, and the extension is not one of "
                   ".ply .pcd .off .obj .xyz .txt .pts .csv .xyzn .xyzrgb .asc)");
}

}  // namespace

ReadResult read_point_cloud_from_memory(std::span<const std::uint8_t> bytes,
                                        const std::string& name, const ReadOptions& options) {
  if (bytes.empty()) throw InputError(name + ": empty file");
  switch (choose_format(bytes, name)) {
    case Format::Ply:
      return read_ply_from_memory(bytes, name, options);
    case Format::Pcd:
      return read_pcd_from_memory(bytes, name, options);
    case Format::Off:
      return read_off_from_memory(bytes, name, options);
    case Format::Obj:
      return read_obj_from_memory(bytes, name, options);
    case Format::Xyz:
    case Format::Unknown:
      break;
  }
  return read_xyz_from_memory(bytes, name, options);
}

ReadResult read_point_cloud(const std::filesystem::path& path, const ReadOptions& options) {
  // PLY files go to read_ply(path), which reads large binary files its own fast way; the other
  // formats are read whole. Only the first bytes are needed to choose.
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(name + ": no such file");
  if (std::filesystem::is_directory(status)) throw InputError(name + ": is a directory");
  if (!std::filesystem::is_regular_file(status)) throw InputError(name + ": not a regular file");
  std::uint8_t head[4096];
  std::size_t head_size = 0;
  {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(name.c_str(), "rb"),
                                                         &std::fclose);
    if (!file) throw InputError(name + ": cannot open file for reading");
    head_size = std::fread(head, 1, sizeof head, file.get());
    if (std::ferror(file.get())) throw InputError(name + ": read error");
  }
  if (head_size == 0) throw InputError(name + ": empty file");
  if (choose_format({head, head_size}, name) == Format::Ply) return read_ply(path, options);
  const auto bytes = io_detail::load_file(path);
  return read_point_cloud_from_memory(bytes, name, options);
}

}  // namespace scanmend
