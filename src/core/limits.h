// The lab's stated input limits and the one validation layer every source goes through: the
// config, `--set`, flags and files. Sizes and counts are checked before anything is allocated;
// vectors and numbers must be finite and in range; each failure is one Error line naming the
// file or key. docs/limits.md is statedLimits() below (`shadelab list --limits --markdown`).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/image.h"

namespace shadelab::limits {

// Peak memory of any command on any input within these limits (a student's laptop with 8 GB):
// `shadelab bench memory` measures the largest render against it. The limits below are set so
// that it holds: an 8K environment (384 MiB of float RGB, its mips, and on GL its RGBA32F
// texture) with a 4096^2 frame (192 MiB, and llvmpipe's 256 MiB RGBA32F target).
inline constexpr long long kMemoryBudgetMiB = 2048;
// Images read (environments, convert inputs): an 8K equirect (8192 x 4096) at most.
inline constexpr long long kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 8192LL * 4096;      // 32 Mi texels
inline constexpr long long kMaxImageValues = kMaxImagePixels * 4; // width x height x channels
// Images written (render, compare, view, convert): at most 16 Mi pixels (4096 x 4096, or 8192
// x 2048); the sweep's frames (bench --size) at most 4 Mi (2048 x 2048).
inline constexpr long long kMaxOutputPixels = 4096LL * 4096;
inline constexpr long long kMaxBenchPixels = 2048LL * 2048;
// A frame's side (output.width and height, --size WxH, bench frame and lights --width, --height).
inline constexpr int kMinFrameSide = 8, kMaxFrameSide = 8192;
// Frames the sweep times per case (bench --frames).
inline constexpr int kMaxBenchFrames = 1000;
// A prefiltered cube chain's base face (prefilter --size): 6 x 2048^2 texels, 288 MiB.
inline constexpr int kMaxPrefilterSize = 2048;
// prefilter --top-exponent (the registry's range for top_exponent) and --check (texels a level).
inline constexpr double kMinTopExponent = 0.01, kMaxTopExponent = 1e4;
inline constexpr int kMaxPrefilterCheck = 100000;
// An environment needs a row per hemisphere and a mip chain: at least 8x4.
inline constexpr int kMinEnvWidth = 8, kMinEnvHeight = 4;
// Finite texels above this are clamped to it (and counted): sums of squares over a whole map
// then stay finite in float. 1e12 is far above any real sky (the sun is ~1.6e9 W/(m^2 sr)).
inline constexpr float kMaxTexel = 1e12f;
// Positions, centres and targets: |component| <= 1e4 m (objects are at most 1e3 m).
inline constexpr double kMaxCoordinate = 1e4;
// Text inputs.
inline constexpr std::uintmax_t kMaxConfigBytes = 1u << 20;     // a config file, 1 MiB
inline constexpr std::size_t kMaxOverrideBytes = 4096;          // one --set or flag value
inline constexpr std::uintmax_t kMaxDirsBytes = 64u << 20;      // an eval --dirs file
inline constexpr long long kMaxDirs = 1000000;                  // directions in it
inline constexpr std::uintmax_t kMaxResultsBytes = 64u << 20;   // an advise --results file
inline constexpr int kMaxConfigNesting = 64;  // arrays, inline tables and dotted keys, together
// The reference cache's folder (bench --cache), least recently used entries removed beyond it.
inline constexpr std::uintmax_t kMaxReferenceCacheBytes = std::uintmax_t(2) << 30;
// Children, killed and named past these: the report step (bench/report.py), and the defaults of
// bench startup's and bench memory's --time-limit, per command; bench peers' run (three.js's grid).
inline constexpr double kReportTimeLimitS = 900, kStartupTimeLimitS = 120, kMemoryTimeLimitS = 1800;
inline constexpr double kPeersTimeLimitS = 3600;
// Sizes of maps made by flags.
inline constexpr int kMaxMapsTableSize = 2048;  // shadelab maps --size n
inline constexpr int kMaxConvertSize = 8192;    // shadelab convert --size n (and the output limit)
// An error line shows at most this many characters of any value it echoes.
inline constexpr std::size_t kMaxEcho = 60;

// Every stated limit as docs/limits.md lists it: what is limited and the limit, its numbers
// taken from the constants above.
struct StatedLimit {
  std::string input, limit;
};
std::vector<StatedLimit> statedLimits();
// "64 MiB", "2 GiB".
std::string bytesText(std::uintmax_t bytes);

// Throws "PATH: WxH with C channels is larger than ..." before any pixel is read.
void checkImageSize(const std::string& path, long long w, long long h, long long channels);
// Throws "WHAT: WxH is larger than ..." for an output image.
void checkOutputSize(const std::string& what, long long w, long long h);
// Throws "PATH: N bytes, larger than the LIMIT-byte limit for WHAT"; also for a missing file
// and for anything checkInputFile refuses.
void checkFileSize(const std::string& path, std::uintmax_t limit, const std::string& what);
// Inputs are regular files (a symbolic link to one is read through): a FIFO, a character or
// block device (/dev/urandom, /dev/zero, a terminal), a socket or a folder is refused before it
// is opened, since reading one could block or never end. Throws "PATH: is a FIFO (a named pipe),
// not a file; WHAT is read from a regular file", or "PATH: no such file".
void checkInputFile(const std::string& path, const std::string& what);
// Outputs are regular files, replaced whole: a path with nothing there or a regular file passes;
// anything else (a device, FIFO, socket or folder) and a symbolic link are refused (a link is
// neither followed nor replaced), and so is a path under a file. Throws "PATH: is a character
// device; an output replaces a regular file only (nothing was written)".
void checkOutputFile(const std::string& path);

// NaN, Inf and negative texels as sanitize() (image.h), then finite values above kMaxTexel
// clamped; one warning line on stderr naming `name` when anything was replaced.
void sanitizeAndReport(Image& img, const std::string& name);

// A number as an error line shows it: the fewest digits (%g, up to 17) that read back as v, so
// that 1000.0000001 is not shown as the bound 1000 it is past.
std::string shortest(double v);
// Whether v, a value held in float (a light's half edge, its length taken in double), lies in
// [lo, hi] at float precision: each bound widened by two float roundings (the value's and its
// length's, 2^-22 relative), so that a bound given exactly (1e-4, a float just below it) is in.
// The config checks what was written, in double, against the bounds themselves.
bool inFloatRange(double v, double lo, double hi);
// A number from a flag or file: finite and in [lo, hi], else "WHAT = V is out of range [lo, hi]".
double number(const std::string& what, double v, double lo, double hi, const std::string& unit = "");
// A point: every component finite and within kMaxCoordinate.
glm::vec3 position(const std::string& what, glm::vec3 v);
// "" when v is a valid position, else why not.
std::string positionProblem(glm::vec3 v);
// A direction: finite, non-zero; normalised in double (float length overflows for 1e20).
glm::vec3 direction(const std::string& what, glm::vec3 v);
// Normalised in double; false when v is not finite or is (nearly) zero.
bool normalizeDirection(glm::vec3 v, glm::vec3& out);

// Parses "x,y,z" or "x y z" (a flag value or a line of a file): three finite numbers.
glm::vec3 parseVec3(const std::string& text, const std::string& what);
// An `eval --dirs` file's text: one "x y z" direction per line, '#' comments and blank lines
// skipped; each normalised. Throws "NAME:LINE: ..." for a bad line or too many of them.
std::vector<glm::vec3> parseDirs(const std::string& text, const std::string& name);
// Reads and parses a --dirs file, its size checked first.
std::vector<glm::vec3> readDirsFile(const std::string& path);
// Reads a whole text file whose size was checked against `limit`, reading at most limit + 1
// bytes (a file that grows while it is read is refused, not followed).
std::string readTextFile(const std::string& path, std::uintmax_t limit, const std::string& what);

// The count of non-finite values in an image; throws "WHAT: N non-finite values ..." if any,
// so that no NaN or Inf is ever written out.
void checkFinite(const Image& img, const std::string& what);
void checkFinite(const std::vector<glm::dvec3>& values, const std::string& what);

// A value as an error line may echo it: at most kMaxEcho characters, control characters shown
// as '?', a long value cut with "..." and its length.
std::string echo(const std::string& value);
// The line a user sees: one line (newlines and control characters become spaces), and any
// run longer than kMaxEcho shortened as echo() does; at most a few hundred characters.
std::string oneLine(const std::string& message);

}  // namespace shadelab::limits
