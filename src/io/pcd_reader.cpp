// The library's own .pcd reader (src/io/pcd_format.h says why and how it differs from PCL's).
//
// Order of work: the header (at most kMaxHeaderBytes) is parsed and checked completely; then the
// number of points is bounded by what the rest of the file can hold, in 64-bit arithmetic with
// overflow checks; only then is anything allocated from header numbers.
#include "pcd_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

namespace plane_ground::io::pcd {

namespace {

namespace fs = std::filesystem;

// A PCD header is a few hundred bytes; this bounds the scan of a file without a DATA line.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
constexpr std::uint64_t kMaxCount = 1'000'000;
// LZF's densest code is a 3-byte back-reference that copies 264 bytes: no block expands more.
constexpr std::uint64_t kLzfMaxExpansion = 88;

enum class Encoding { kAscii, kBinary, kCompressed };

struct Header {
  std::vector<Field> fields;  // as PCL's reader sets them
  std::vector<std::uint32_t> element_sizes;
  std::vector<char> type_letters;  // I, U or F
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint64_t points = 0;
  std::uint32_t point_step = 0;
  std::uint64_t values = 0;       // ascii tokens a point, padding included
  std::uint64_t stored_step = 0;  // bytes a point in a compressed block (no padding)
  Encoding encoding = Encoding::kAscii;
  std::size_t data_offset = 0;  // first byte after the DATA line
  std::size_t lines = 0;        // header lines, for ascii line numbers
  Viewpoint viewpoint;          // VIEWPOINT, the orientation normalized (PCL's defaults if none)
};

bool is_padding(const Field& f) {
  return f.name == "_";
}

// A token as it may appear in a one-line message: printable ASCII, at most 40 characters.
std::string shown(std::string_view token) {
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > 40) out += "...";
  return out + "'";
}

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

// Tokens of a line separated by spaces, tabs and carriage returns (PCL's separators).
void split(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

// The whole token as a number of type T: no surrounding text, no '+', no overflow; floating-point
// values outside T's range (overflow or underflow to zero) fail too.
template <typename T>
bool parse_number(std::string_view token, T& out) {
  if (token.empty()) return false;
  T value{};
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec != std::errc() || result.ptr != token.data() + token.size()) return false;
  out = value;
  return true;
}

bool mul_overflows(std::uint64_t a, std::uint64_t b, std::uint64_t& product) {
  return __builtin_mul_overflow(a, b, &product);
}

[[noreturn]] void invalid(const std::string& path, const std::string& reason) {
  throw std::runtime_error(path + ": not a valid PCD file (" + reason + ")");
}

std::uint8_t datatype_of(char type, std::uint64_t size) {
  using F = Field;
  switch (type) {
    case 'I':
      return size == 1 ? F::INT8 : size == 2 ? F::INT16 : size == 4 ? F::INT32 : F::INT64;
    case 'U':
      return size == 1 ? F::UINT8 : size == 2 ? F::UINT16 : size == 4 ? F::UINT32 : F::UINT64;
    default:
      return size == 4 ? F::FLOAT32 : F::FLOAT64;
  }
}

Header parse_header(const std::string& path, std::string_view text, std::uint64_t file_size) {
  Header h;
  std::vector<std::string_view> names, tokens;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<char> types;
  bool seen_fields = false, seen_size = false, seen_type = false, seen_count = false;
  bool seen_width = false, seen_height = false, seen_points = false, seen_version = false;
  bool seen_viewpoint = false;
  std::uint64_t width = 0, height = 0, points = 0;
  std::size_t pos = 0;
  for (bool data_line = false; !data_line;) {
    if (pos >= text.size()) {
      if (text.size() < file_size)
        invalid(path, "no DATA line in the first " + std::to_string(kMaxHeaderBytes) + " bytes");
      invalid(path, "no DATA line: the header ends with the file");
    }
    const std::size_t newline = text.find('\n', pos);
    if (newline == std::string_view::npos && text.size() < file_size)
      invalid(path, "no DATA line in the first " + std::to_string(kMaxHeaderBytes) + " bytes");
    const std::size_t end = newline == std::string_view::npos ? text.size() : newline;
    const std::string_view line = text.substr(pos, end - pos);
    pos = newline == std::string_view::npos ? text.size() : newline + 1;
    const std::string at = "line " + std::to_string(++h.lines) + ": ";

    split(line, tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;  // blank line or comment
    const std::string_view key = tokens[0];
    const std::size_t args = tokens.size() - 1;
    auto once = [&](bool& seen, const char* name) {
      if (seen) invalid(path, at + "two " + name + " lines");
      seen = true;
    };
    auto one_arg = [&](const char* name) {
      if (args != 1) invalid(path, at + name + " needs one value, found " + std::to_string(args));
    };

    if (key == "VERSION") {
      once(seen_version, "VERSION");
      one_arg("VERSION");
    } else if (key == "FIELDS" || key == "COLUMNS") {  // COLUMNS: PCD v0.5
      once(seen_fields, "FIELDS");
      if (args == 0) invalid(path, at + "FIELDS lists no fields");
      names.assign(tokens.begin() + 1, tokens.end());
    } else if (key == "SIZE") {
      once(seen_size, "SIZE");
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        std::uint64_t size = 0;
        if (!parse_number(tokens[i], size) || (size != 1 && size != 2 && size != 4 && size != 8))
          invalid(path, at + "SIZE of field " + std::to_string(i - 1) + " (" + shown(tokens[i]) +
                            ") is not 1, 2, 4 or 8");
        sizes.push_back(size);
      }
    } else if (key == "TYPE") {
      once(seen_type, "TYPE");
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        if (tokens[i] != "I" && tokens[i] != "U" && tokens[i] != "F")
          invalid(path, at + "TYPE of field " + std::to_string(i - 1) + " (" + shown(tokens[i]) +
                            ") is not I, U or F");
        types.push_back(tokens[i][0]);
      }
    } else if (key == "COUNT") {
      once(seen_count, "COUNT");
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        std::uint64_t count = 0;
        if (!parse_number(tokens[i], count) || count < 1 || count > kMaxCount)
          invalid(path, at + "COUNT of field " + std::to_string(i - 1) + " (" + shown(tokens[i]) +
                            ") is not in [1, " + std::to_string(kMaxCount) + "]");
        counts.push_back(count);
      }
    } else if (key == "WIDTH" || key == "HEIGHT") {
      const bool is_width = key == "WIDTH";
      once(is_width ? seen_width : seen_height, is_width ? "WIDTH" : "HEIGHT");
      one_arg(is_width ? "WIDTH" : "HEIGHT");
      std::uint32_t v = 0;
      if (!parse_number(tokens[1], v))
        invalid(path, at + std::string(key) + " " + shown(tokens[1]) +
                          " is not a whole number in [0, 4294967295]");
      (is_width ? width : height) = v;
    } else if (key == "POINTS") {
      once(seen_points, "POINTS");
      one_arg("POINTS");
      if (!parse_number(tokens[1], points))
        invalid(path, at + "POINTS " + shown(tokens[1]) + " is not a whole number");
    } else if (key == "VIEWPOINT") {
      once(seen_viewpoint, "VIEWPOINT");
      if (args != 7)
        invalid(path, at + "VIEWPOINT needs 7 values (tx ty tz qw qx qy qz), found " +
                          std::to_string(args));
      double v[7];
      for (std::size_t i = 1; i < tokens.size(); ++i) {
        if (!parse_number(tokens[i], v[i - 1]) || !std::isfinite(v[i - 1]))
          invalid(path, at + "VIEWPOINT value " + shown(tokens[i]) + " is not a finite number");
      }
      // PCL's reader: origin (tx, ty, tz, 0), orientation Quaternionf(qw, qx, qy, qz).
      h.viewpoint.origin = Eigen::Vector4f(static_cast<float>(v[0]), static_cast<float>(v[1]),
                                           static_cast<float>(v[2]), 0.f);
      const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
      if (!(norm > 1e-6) || !std::isfinite(norm))
        invalid(path, at + "VIEWPOINT orientation (qw qx qy qz) is zero, not a rotation");
      h.viewpoint.orientation =
          Eigen::Quaternionf(static_cast<float>(v[3] / norm), static_cast<float>(v[4] / norm),
                             static_cast<float>(v[5] / norm), static_cast<float>(v[6] / norm));
    } else if (key == "DATA") {
      one_arg("DATA");
      if (tokens[1] == "ascii") {
        h.encoding = Encoding::kAscii;
      } else if (tokens[1] == "binary") {
        h.encoding = Encoding::kBinary;
      } else if (tokens[1] == "binary_compressed") {
        h.encoding = Encoding::kCompressed;
      } else {
        invalid(path,
                at + "DATA " + shown(tokens[1]) + " is not ascii, binary or binary_compressed");
      }
      h.data_offset = pos;
      data_line = true;
    } else {
      invalid(path, at + shown(key) + " is not a PCD header key");
    }
  }

  const std::string where = "header before DATA: ";
  if (!seen_fields) invalid(path, where + "no FIELDS line");
  if (!seen_size) invalid(path, where + "no SIZE line");
  if (!seen_type) invalid(path, where + "no TYPE line");
  if (!seen_count) counts.assign(names.size(), 1);
  if (sizes.size() != names.size() || types.size() != names.size() ||
      counts.size() != names.size()) {
    const std::string listed = std::to_string(names.size()) + ", " + std::to_string(sizes.size()) +
                               ", " + std::to_string(types.size());
    if (seen_count)
      invalid(path, "FIELDS, SIZE, TYPE and COUNT list " + listed + ", " +
                        std::to_string(counts.size()) + " entries");
    invalid(path, "FIELDS, SIZE and TYPE list " + listed + " entries");
  }

  std::uint64_t offset = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (types[i] == 'F' && sizes[i] != 4 && sizes[i] != 8)
      invalid(path, "field " + shown(names[i]) + " has TYPE F and SIZE " +
                        std::to_string(sizes[i]) + " (F takes 4 or 8)");
    Field field;
    field.name = std::string(names[i]);
    field.offset = static_cast<std::uint32_t>(offset);
    field.datatype = datatype_of(types[i], sizes[i]);
    field.count = static_cast<std::uint32_t>(counts[i]);
    h.fields.push_back(field);
    h.element_sizes.push_back(static_cast<std::uint32_t>(sizes[i]));
    h.type_letters.push_back(types[i]);
    // Each term is at most 8 x 1e6 and there are fewer than 64 Ki fields: no 64-bit overflow.
    offset += sizes[i] * counts[i];
    h.values += counts[i];
    if (!is_padding(field)) h.stored_step += sizes[i] * counts[i];
    if (offset > std::numeric_limits<std::uint32_t>::max())
      invalid(path,
              "a point of " + std::to_string(offset) + "+ bytes exceeds PCL's 32-bit offsets");
  }
  h.point_step = static_cast<std::uint32_t>(offset);

  if (!seen_width) {
    if (seen_height && height != 1)
      invalid(path, "HEIGHT " + std::to_string(height) + " without a WIDTH");
    if (!seen_points) invalid(path, "neither POINTS nor WIDTH");
    if (points > std::numeric_limits<std::uint32_t>::max())
      invalid(path, "POINTS " + std::to_string(points) + " without WIDTH and HEIGHT exceeds " +
                        "4294967295 points a row");
    width = points;
    height = 1;
  } else {
    if (!seen_height) height = 1;
    const std::uint64_t product = width * height;  // both < 2^32: no overflow
    if (!seen_points) points = product;
    if (points != product)
      invalid(path, "POINTS " + std::to_string(points) + " is not WIDTH x HEIGHT = " +
                        std::to_string(width) + " x " + std::to_string(height));
  }
  h.width = static_cast<std::uint32_t>(width);
  h.height = static_cast<std::uint32_t>(height);
  h.points = points;
  return h;
}

// One ascii token into `dst` as `field`'s type; false if it is not a value of that type.
bool parse_value(std::string_view token, std::uint8_t datatype, std::uint8_t* dst) {
  auto store = [dst](auto value) {
    std::memcpy(dst, &value, sizeof(value));
    return true;
  };
  auto as = [&](auto zero) {
    decltype(zero) value = zero;
    return parse_number(token, value) && store(value);
  };
  // "nan" as PCL's reader stores it (the quiet NaN of the type), whatever sign or payload
  // from_chars would give.
  const bool nan_token = token.size() == 3 && (token[0] | 0x20) == 'n' &&
                         (token[1] | 0x20) == 'a' && (token[2] | 0x20) == 'n';
  using F = Field;
  switch (datatype) {
    case F::INT8:
      return as(std::int8_t{0});
    case F::UINT8:
      return as(std::uint8_t{0});
    case F::INT16:
      return as(std::int16_t{0});
    case F::UINT16:
      return as(std::uint16_t{0});
    case F::INT32:
      return as(std::int32_t{0});
    case F::UINT32:
      return as(std::uint32_t{0});
    case F::INT64:
      return as(std::int64_t{0});
    case F::UINT64:
      return as(std::uint64_t{0});
    case F::FLOAT32:
      return nan_token ? store(std::numeric_limits<float>::quiet_NaN()) : as(0.f);
    default:
      return nan_token ? store(std::numeric_limits<double>::quiet_NaN()) : as(0.0);
  }
}

void read_ascii(const std::string& path, const Header& h, std::string_view body, Cloud& cloud) {
  std::vector<std::string_view> tokens;
  tokens.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(h.values, 4096)) + 1);
  std::size_t pos = 0, line_number = h.lines;
  for (std::uint64_t point = 0; point < h.points;) {
    if (pos >= body.size())
      invalid(path, "truncated: the ascii data ends after " + std::to_string(point) + " of " +
                        std::to_string(h.points) + " points");
    const std::size_t newline = body.find('\n', pos);
    const std::size_t end = newline == std::string_view::npos ? body.size() : newline;
    const std::string_view line = body.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    split(line, tokens);
    if (tokens.empty()) continue;  // blank lines are skipped, as PCL does
    auto at = [&] {
      return "ascii point " + std::to_string(point) + " (line " + std::to_string(line_number) + ")";
    };
    if (tokens.size() != h.values)
      invalid(path, at() + " has " + std::to_string(tokens.size()) + " values, expected " +
                        std::to_string(h.values));
    std::uint8_t* dst = cloud.data.data() + point * h.point_step;
    std::size_t t = 0;
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
      const Field& field = h.fields[f];
      if (is_padding(field)) {  // padding values are skipped and stay zero, as in PCL's reader
        t += field.count;
        continue;
      }
      for (std::uint32_t c = 0; c < field.count; ++c, ++t)
        if (!parse_value(tokens[t], field.datatype,
                         dst + field.offset + std::size_t{c} * h.element_sizes[f]))
          invalid(path, at() + ", field " + shown(field.name) + ": " + shown(tokens[t]) +
                            " is not a value of TYPE " + h.type_letters[f] + " SIZE " +
                            std::to_string(h.element_sizes[f]));
    }
    ++point;
  }
}

// PCL's is_dense: no NaN or infinite value in any floating-point field.
bool all_finite(const Cloud& cloud, const Header& h) {
  for (std::uint64_t i = 0; i < h.points; ++i) {
    const std::uint8_t* point = cloud.data.data() + i * h.point_step;
    for (const Field& f : h.fields) {
      for (std::uint32_t c = 0; c < f.count; ++c) {
        if (f.datatype == Field::FLOAT32) {
          float v;
          std::memcpy(&v, point + f.offset + std::size_t{c} * sizeof(float), sizeof(float));
          if (!std::isfinite(v)) return false;
        } else if (f.datatype == Field::FLOAT64) {
          double v;
          std::memcpy(&v, point + f.offset + std::size_t{c} * sizeof(double), sizeof(double));
          if (!std::isfinite(v)) return false;
        }
      }
    }
  }
  return true;
}

void read_bytes(std::ifstream& in, const std::string& path, std::uint64_t offset, void* dst,
                std::uint64_t size) {
  if (size == 0) return;
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  if (!in.read(static_cast<char*>(dst), static_cast<std::streamsize>(size)))
    throw std::runtime_error(path + ": truncated: read " + std::to_string(in.gcount()) + " of " +
                             std::to_string(size) + " bytes at offset " + std::to_string(offset));
}

std::uint32_t little_endian_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

}  // namespace

std::string lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                           std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const std::size_t at = ip;
    const unsigned control = in[ip++];
    if (control < 32) {  // a literal run of control + 1 bytes
      const std::size_t length = control + 1;
      if (length > in_size - ip)
        return "literal run of " + std::to_string(length) + " bytes at input byte " +
               std::to_string(at) + " passes the end of the block";
      if (length > out_size - op)
        return "output longer than the declared " + std::to_string(out_size) + " bytes";
      std::memcpy(out + op, in + ip, length);
      ip += length;
      op += length;
      continue;
    }
    // A back-reference: length (control >> 5) + 2, or 7 + next byte + 2.
    std::size_t length = control >> 5;
    if (length == 7) {
      if (ip >= in_size)
        return "back-reference at input byte " + std::to_string(at) + " cut off by the block end";
      length += in[ip++];
    }
    length += 2;
    if (ip >= in_size)
      return "back-reference at input byte " + std::to_string(at) + " cut off by the block end";
    const std::size_t distance = ((std::size_t{control} & 31) << 8) + in[ip++] + 1;
    if (distance > op)
      return "back-reference at input byte " + std::to_string(at) + " reaches " +
             std::to_string(distance) + " bytes back from output byte " + std::to_string(op);
    if (length > out_size - op)
      return "output longer than the declared " + std::to_string(out_size) + " bytes";
    // Byte by byte: a reference may overlap the bytes it writes (a repeated pattern).
    for (std::size_t k = 0; k < length; ++k, ++op) out[op] = out[op - distance];
  }
  if (op != out_size)
    return "output of " + std::to_string(op) + " bytes is shorter than the declared " +
           std::to_string(out_size);
  return {};
}

Cloud read_pcd_file(const std::string& path, Viewpoint& viewpoint) {
  std::error_code ec;
  const std::uint64_t file_size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot read its size (" + ec.message() + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(file_size, kMaxHeaderBytes)),
                   '\0');
  read_bytes(in, path, 0, head.data(), head.size());
  const Header h = parse_header(path, head, file_size);

  const std::uint64_t left = file_size - h.data_offset;
  const std::string n = std::to_string(h.points);
  std::uint64_t out_bytes = 0;
  const bool out_overflows = mul_overflows(h.points, h.point_step, out_bytes);
  std::uint64_t ascii_values = 0;
  switch (h.encoding) {
    case Encoding::kBinary:
      if (out_overflows || out_bytes > left)
        throw std::runtime_error(path + ": truncated: " + n + " points of " +
                                 std::to_string(h.point_step) + " bytes cannot fit in a file of " +
                                 std::to_string(file_size) + " bytes (" + std::to_string(left) +
                                 " after the header)");
      break;
    case Encoding::kAscii:
      // An ascii value takes at least one byte.
      if (mul_overflows(h.points, h.values, ascii_values) || ascii_values > left)
        invalid(path, n + " ascii points of " + std::to_string(h.values) +
                          " values cannot fit in a file of " + std::to_string(file_size) +
                          " bytes");
      break;
    case Encoding::kCompressed:
      break;
  }

  Cloud cloud;
  cloud.width = h.width;
  cloud.height = h.height;
  cloud.fields = h.fields;
  cloud.point_step = h.point_step;
  cloud.is_bigendian = false;
  std::uint64_t row_step = 0;
  if (mul_overflows(h.width, h.point_step, row_step) ||
      row_step > std::numeric_limits<std::uint32_t>::max())
    invalid(path, "a row of " + std::to_string(h.width) + " points of " +
                      std::to_string(h.point_step) + " bytes exceeds PCL's 32-bit row_step");
  cloud.row_step = static_cast<std::uint32_t>(row_step);

  if (h.encoding == Encoding::kCompressed) {
    if (left < 8)
      throw std::runtime_error(path + ": truncated: no compressed block after the header");
    std::uint8_t sizes[8];
    read_bytes(in, path, h.data_offset, sizes, sizeof(sizes));
    const std::uint64_t compressed = little_endian_u32(sizes);
    const std::uint64_t uncompressed = little_endian_u32(sizes + 4);
    const std::string bad = "corrupt compressed block: ";
    if (compressed > left - 8)
      invalid(path, bad + std::to_string(compressed) + " bytes declared, " +
                        std::to_string(left - 8) + " in the file");
    std::uint64_t stored = 0;
    if (mul_overflows(h.points, h.stored_step, stored))
      invalid(path, bad + n + " points of " + std::to_string(h.stored_step) +
                        " stored bytes cannot fit in a file of " + std::to_string(file_size) +
                        " bytes");
    if (uncompressed != stored)
      invalid(path, bad + std::to_string(uncompressed) + " bytes uncompressed declared, " + n +
                        " points of " + std::to_string(h.stored_step) + " stored bytes need " +
                        std::to_string(stored));
    // Padding fields are not stored: bound the padded cloud by LZF's maximal expansion too.
    if (out_overflows || out_bytes > kLzfMaxExpansion * compressed)
      invalid(path, bad + n + " points of " + std::to_string(h.point_step) +
                        " bytes cannot come out of " + std::to_string(compressed) +
                        " compressed bytes");
    std::vector<std::uint8_t> block(static_cast<std::size_t>(compressed));
    read_bytes(in, path, h.data_offset + 8, block.data(), compressed);
    std::vector<std::uint8_t> planes(static_cast<std::size_t>(uncompressed));
    const std::string error =
        lzf_decompress(block.data(), block.size(), planes.data(), planes.size());
    if (!error.empty()) invalid(path, bad + error);
    // Field-major planes (every point's field 0, then field 1, ...) into packed points.
    cloud.data.assign(static_cast<std::size_t>(out_bytes), 0);
    std::size_t plane = 0;
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
      const Field& field = h.fields[f];
      if (is_padding(field)) continue;
      const std::size_t size = std::size_t{h.element_sizes[f]} * field.count;
      for (std::uint64_t i = 0; i < h.points; ++i)
        std::memcpy(cloud.data.data() + i * h.point_step + field.offset,
                    planes.data() + plane + i * size, size);
      plane += static_cast<std::size_t>(h.points) * size;
    }
  } else if (h.encoding == Encoding::kBinary) {
    cloud.data.resize(static_cast<std::size_t>(out_bytes));
    read_bytes(in, path, h.data_offset, cloud.data.data(), out_bytes);
  } else {
    cloud.data.assign(static_cast<std::size_t>(out_bytes), 0);
    std::string body(static_cast<std::size_t>(left), '\0');
    read_bytes(in, path, h.data_offset, body.data(), left);
    read_ascii(path, h, body, cloud);
  }
  cloud.is_dense = all_finite(cloud, h);
  viewpoint = h.viewpoint;
  return cloud;
}

}  // namespace plane_ground::io::pcd
