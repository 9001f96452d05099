#include "core/limits.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace shadelab::limits {
namespace fs = std::filesystem;

namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
std::string mib(std::uintmax_t bytes) { return num(double(bytes) / (1u << 20)) + " MiB"; }

// As docs/limits.md writes numbers: 1,000,000; 1e12; 32 Mi (2^20 units); 2 GiB.
std::string grouped(long long n) {
  const std::string d = std::to_string(n);
  std::string out;
  for (size_t i = 0; i < d.size(); ++i) {
    if (i > 0 && (d.size() - i) % 3 == 0 && n >= 10000) out += ',';
    out += d[i];
  }
  return out;
}
std::string sci(double x) {
  const int e = int(std::lround(std::log10(x)));
  if (!(x >= 1e4 && std::abs(x - std::pow(10.0, e)) <= 1e-6 * x)) return num(x);  // kMaxTexel is a float
  std::string s = "1e";
  s += std::to_string(e);
  return s;
}
std::string mebi(long long n) { return std::to_string(n >> 20) + " Mi"; }
std::string side(long long w, long long h) { return std::to_string(w) + "\u00d7" + std::to_string(h); }
}  // namespace

std::string bytesText(std::uintmax_t b) { return b >= (std::uintmax_t(1) << 30) ? num(double(b) / double(1u << 30)) + " GiB" : mib(b); }

std::vector<StatedLimit> statedLimits() {
  // The largest equirect (2:1) within the pixel limit, and the largest cube face list (6n x n).
  const long long eqH = std::llround(std::sqrt(double(kMaxImagePixels) / 2));
  long long cubeN = 1;
  while (6 * (cubeN + 1) * (cubeN + 1) <= kMaxOutputPixels) ++cubeN;
  const std::string frame = std::to_string(kMinFrameSide) + " to " + std::to_string(kMaxFrameSide);
  return {
      {"an image read (environment, `convert --from`)",
       "a regular file; at most " + std::to_string(kMaxImageSide) + " per side, " + side(2 * eqH, eqH) + " = " +
           mebi(kMaxImagePixels) + " pixels, " + mebi(kMaxImageValues) +
           " values (w\u00b7h\u00b7channels), checked from the header before pixels are read; an environment at least " +
           side(kMinEnvWidth, kMinEnvHeight)},
      {"texel values", "finite, 0 to " + sci(kMaxTexel) + "; subnormal values (below 1.2e-38) are flushed to 0 when read ([Images read](usage.md#images-read))"},
      {"`output.width`, `output.height`, `--size WxH`",
       frame + " each, at most " + mebi(kMaxOutputPixels) + " pixels; `bench --size` at most " + mebi(kMaxBenchPixels) +
           " pixels; `bench frame`/`lights` `--width`\u00d7`--height` " + mebi(kMaxOutputPixels)},
      {"an image written (`convert`, `prefilter`, `render`)",
       "a regular file or nothing there; at most " + mebi(kMaxOutputPixels) + " pixels; `convert --size n` 1 to " +
           std::to_string(kMaxConvertSize) + " with aspectW\u00b7n \u00d7 aspectH\u00b7n within that (cube: n \u2264 " +
           std::to_string(cubeN) + ")"},
      {"`maps --size n`", "1 to " + std::to_string(kMaxMapsTableSize)},
      {"`prefilter`", "`--size` a power of two in [2, " + std::to_string(kMaxPrefilterSize) +
                          "], `--levels` 2 to log2(size)+1, `--top-exponent` " + sci(kMinTopExponent) + " to " +
                          sci(kMaxTopExponent) + ", `--check` 0 to " + grouped(kMaxPrefilterCheck)},
      {"`bench --frames`", "1 to " + std::to_string(kMaxBenchFrames)},
      {"positions (camera, targets, object centres, light positions)",
       "finite, \\|x\\|, \\|y\\|, \\|z\\| \u2264 " + sci(kMaxCoordinate) + " m"},
      {"directions (flags, `--dirs`, parameters, light directions)", "finite, non-zero; normalised in double"},
      {"a config file; one `--set` or flag value",
       bytesText(kMaxConfigBytes) + "; " + std::to_string(kMaxOverrideBytes) + " characters; nested at most " +
           std::to_string(kMaxConfigNesting) + " deep (arrays, inline tables, dotted keys)"},
      {"an `eval --dirs` file", bytesText(kMaxDirsBytes) + " and " + grouped(kMaxDirs) + " directions"},
      {"an `advise --results` file", bytesText(kMaxResultsBytes) + ", its schema, every row's keys, types, figures and technique checked"},
      {"the reference cache (`bench --cache`)",
       "each entry checked (header against the job and the file's size, key, finite values): a bad one is one warning "
       "and rendered again; the folder at most " + bytesText(kMaxReferenceCacheBytes) + ", least recently used removed first"},
      {"the precompute cache (`--precompute-cache`, `$SHADELAB_PRECOMPUTE_CACHE`)",
       "each entry checked (its size against its header, key, checksum, every count against what is left, finite values): "
       "a bad one is one warning and made again; the folder at most " + bytesText(kMaxReferenceCacheBytes) +
           ", least recently used removed first"},
      {"children", "the report step " + num(kReportTimeLimitS) + " s; `bench startup --time-limit` (" + num(kStartupTimeLimitS) +
                       " s), `bench memory --time-limit` (" + num(kMemoryTimeLimitS) + " s) per command; `bench peers`' run " +
                       num(kPeersTimeLimitS) + " s"},
      {"numeric flags (`--fail-rel-rmse`, `--warn-rel-rmse`, `--fail-outliers`, `--max-error`, `--rotation`, ...)",
       "finite and in range; NaN is refused"},
  };
}

void checkImageSize(const std::string& path, long long w, long long h, long long channels) {
  const std::string dims = std::to_string(w) + "x" + std::to_string(h) + " with " + std::to_string(channels) + " channel(s)";
  if (w <= 0 || h <= 0 || channels <= 0) throw Error(path + ": image has no pixels (" + dims + ")");
  if (w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxImagePixels || w * h * channels > kMaxImageValues)
    throw Error(path + ": declares " + dims + ", larger than the limit for an input image (at most " +
                std::to_string(kMaxImageSide) + " per side, " + std::to_string(kMaxImagePixels) + " pixels, " +
                std::to_string(kMaxImageValues) + " values; docs/limits.md)");
}

void checkOutputSize(const std::string& what, long long w, long long h) {
  if (w <= 0 || h <= 0 || w > kMaxImageSide * 8 || h > kMaxImageSide * 8 || w * h > kMaxOutputPixels)
    throw Error(what + ": an output of " + std::to_string(w) + "x" + std::to_string(h) +
                " is outside the limit (at least 1x1, at most " + std::to_string(kMaxOutputPixels) + " pixels)");
}

namespace {
// What a file system entry is, for an error line ("" for a regular file).
std::string kindOf(fs::file_type t) {
  switch (t) {
    case fs::file_type::regular: return "";
    case fs::file_type::directory: return "a folder";
    case fs::file_type::symlink: return "a symbolic link";
    case fs::file_type::block: return "a block device";
    case fs::file_type::character: return "a character device";
    case fs::file_type::fifo: return "a FIFO (a named pipe)";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}
}  // namespace

void checkInputFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw Error(path + ": no such file");
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  if (st.type() == fs::file_type::directory) throw Error(path + ": is a folder, not " + what);
  if (st.type() != fs::file_type::regular)
    throw Error(path + ": is " + kindOf(st.type()) + ", not a file; " + what + " is read from a regular file");
}

void checkOutputFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (st.type() == fs::file_type::symlink)
    throw Error(path + ": is a symbolic link; an output replaces a regular file only, and a link is not followed "
                "(give the path it points to; nothing was written)");
  if (st.type() != fs::file_type::not_found && st.type() != fs::file_type::regular)
    throw Error(path + ": is " + kindOf(st.type()) + "; an output replaces a regular file only (nothing was written)");
  for (fs::path d = fs::path(path).parent_path(); !d.empty() && d != d.parent_path(); d = d.parent_path()) {
    const fs::file_status ds = fs::status(d, ec);
    if (ds.type() == fs::file_type::not_found) continue;
    if (ds.type() != fs::file_type::directory)
      throw Error(path + ": " + d.string() + " is " + (ds.type() == fs::file_type::regular ? "a file" : kindOf(ds.type())) +
                  ", not a folder (nothing was written)");
    break;  // an existing folder: the rest of the way exists too
  }
}

void checkFileSize(const std::string& path, std::uintmax_t limit, const std::string& what) {
  checkInputFile(path, what);
  std::error_code ec;
  const std::uintmax_t n = fs::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  if (n > limit)
    throw Error(path + ": " + std::to_string(n) + " bytes, larger than the " + mib(limit) + " limit for " + what);
}

void sanitizeAndReport(Image& img, const std::string& name) {
  const SanitizeReport rep = sanitize(img);
  size_t clamped = 0;
  for (glm::vec3& p : img.pixels)
    for (int c = 0; c < 3; ++c)
      if (p[c] > kMaxTexel) p[c] = kMaxTexel, ++clamped;
  if (rep.total() + clamped == 0) return;
  std::string huge;
  if (clamped) huge = ", clamped " + std::to_string(clamped) + " above the limit of " + num(kMaxTexel);
  std::fprintf(stderr,
               "warning: %s: replaced %zu NaN, %zu +Inf, %zu -Inf, %zu negative and %zu subnormal texel values%s "
               "(NaN/-Inf/negative/subnormal -> 0, +Inf -> largest finite value of the channel)\n",
               name.c_str(), rep.nan, rep.posInf, rep.negInf, rep.negative, rep.subnormal, huge.c_str());
}

std::string shortest(double v) {
  char b[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

bool inFloatRange(double v, double lo, double hi) {
  constexpr double kSlack = 0x1p-22;  // two float roundings, relative
  return v >= lo - std::abs(lo) * kSlack && v <= hi + std::abs(hi) * kSlack;
}

double number(const std::string& what, double v, double lo, double hi, const std::string& unit) {
  if (!(v >= lo && v <= hi))
    throw Error(what + " = " + shortest(v) + " is out of range [" + num(lo) + ", " + num(hi) + "]" + (unit.empty() ? "" : " " + unit));
  return v;
}

std::string positionProblem(glm::vec3 v) {
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(v[c])) return "must be finite";
    if (std::fabs(v[c]) > kMaxCoordinate) return "must lie within " + num(kMaxCoordinate) + " m of the origin per axis";
  }
  return "";
}

glm::vec3 position(const std::string& what, glm::vec3 v) {
  if (std::string why = positionProblem(v); !why.empty())
    throw Error(what + " = [" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "] " + why);
  return v;
}

bool normalizeDirection(glm::vec3 v, glm::vec3& out) {
  const glm::dvec3 d(v);
  if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z)) return false;
  const double m = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
  if (!(m > 1e-30)) return false;
  const glm::dvec3 s = d / m;  // scaled first: no overflow or underflow in the length
  const double len = std::sqrt(glm::dot(s, s));
  out = glm::vec3(s / len);
  return true;
}

glm::vec3 direction(const std::string& what, glm::vec3 v) {
  glm::vec3 n;
  if (!normalizeDirection(v, n)) throw Error(what + ": expected a finite, non-zero direction");
  return n;
}

glm::vec3 parseVec3(const std::string& text, const std::string& what) {
  std::string t = text.substr(0, std::min<size_t>(text.size(), kMaxOverrideBytes));
  for (char& ch : t)
    if (ch == ',') ch = ' ';
  std::istringstream is(t);
  double x, y, z;
  std::string extra;
  if (text.size() > kMaxOverrideBytes || !(is >> x >> y >> z) || (is >> extra))
    throw Error(what + " '" + echo(text) + "': expected three numbers x,y,z");
  const float lim = std::numeric_limits<float>::max();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || std::fabs(x) > lim || std::fabs(y) > lim || std::fabs(z) > lim)
    throw Error(what + " '" + echo(text) + "': expected finite numbers");
  return glm::vec3(float(x), float(y), float(z));
}

std::vector<glm::vec3> parseDirs(const std::string& text, const std::string& name) {
  std::vector<glm::vec3> out;
  std::istringstream in(text);
  std::string line;
  for (long long n = 1; std::getline(in, line); ++n) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (static_cast<long long>(out.size()) >= kMaxDirs)
      throw Error(name + ":" + std::to_string(n) + ": more than " + std::to_string(kMaxDirs) + " directions (the limit)");
    glm::vec3 d;
    try {
      if (!normalizeDirection(parseVec3(line, "line"), d)) throw Error("zero");
    } catch (const Error&) {
      throw Error(name + ":" + std::to_string(n) + ": expected 'x y z' (a finite, non-zero direction), got '" + echo(line) + "'");
    }
    out.push_back(d);
  }
  return out;
}

std::string readTextFile(const std::string& path, std::uintmax_t limit, const std::string& what) {
  checkFileSize(path, limit, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  std::string text(size_t(std::min<std::uintmax_t>(limit, 1u << 20)), '\0');
  size_t got = 0;
  while (in) {
    if (got == text.size()) {
      if (got > limit) break;
      text.resize(size_t(std::min<std::uintmax_t>(limit + 1, std::max<size_t>(4096, 2 * text.size()))));
    }
    in.read(text.data() + got, std::streamsize(text.size() - got));
    got += size_t(in.gcount());
  }
  if (got > limit) throw Error(path + ": grew past the " + mib(limit) + " limit for " + what + " while it was read");
  if (in.bad()) throw Error(path + ": cannot read (" + std::strerror(errno) + ")");
  text.resize(got);
  return text;
}

std::vector<glm::vec3> readDirsFile(const std::string& path) {
  return parseDirs(readTextFile(path, kMaxDirsBytes, "a --dirs file"), path);
}

void checkFinite(const Image& img, const std::string& what) {
  size_t bad = 0;
  for (const glm::vec3& p : img.pixels)
    for (int c = 0; c < 3; ++c) bad += !std::isfinite(p[c]);
  if (bad) throw Error(what + ": " + std::to_string(bad) + " non-finite values computed; nothing written (please report this)");
}

void checkFinite(const std::vector<glm::dvec3>& values, const std::string& what) {
  size_t bad = 0;
  for (const glm::dvec3& v : values)
    for (int c = 0; c < 3; ++c) bad += !std::isfinite(v[c]) || std::fabs(v[c]) > std::numeric_limits<float>::max();
  if (bad) throw Error(what + ": " + std::to_string(bad) + " non-finite values computed; nothing printed (please report this)");
}

std::string echo(const std::string& value) {
  std::string s;
  for (size_t i = 0; i < value.size() && s.size() < kMaxEcho; ++i) {
    const unsigned char c = value[i];
    s += (c < 0x20 || c == 0x7f) ? '?' : char(c);
  }
  if (value.size() > kMaxEcho) s += "... (" + std::to_string(value.size()) + " characters)";
  return s;
}

std::string oneLine(const std::string& message) {
  constexpr size_t kMaxLine = 600, kMaxRun = 200;
  std::string s;
  size_t run = 0;  // characters since the last space
  for (size_t i = 0; i < message.size(); ++i) {
    unsigned char c = message[i];
    if (c < 0x20 || c == 0x7f) c = ' ';
    if (c == ' ') {
      if (!s.empty() && s.back() == ' ') continue;
      run = 0;
    } else if (++run > kMaxRun) {
      if (run == kMaxRun + 1) s += "...";
      continue;
    }
    s += char(c);
    if (s.size() >= kMaxLine) {
      s += "... (" + std::to_string(message.size()) + " characters in all)";
      break;
    }
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace shadelab::limits
