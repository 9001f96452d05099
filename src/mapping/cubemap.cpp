#include "mapping/cubemap.h"

#include <algorithm>
#include <cmath>

namespace shadelab::mapping {

static double areaElement(double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); }

double cubeRectSolidAngle(double x0, double x1, double y0, double y1) {
  return areaElement(x0, y0) - areaElement(x0, y1) - areaElement(x1, y0) + areaElement(x1, y1);
}

double cubeTexelSolidAngle(int i, int j, int n) {
  return cubeRectSolidAngle(2.0 * i / n - 1.0, 2.0 * (i + 1) / n - 1.0, 2.0 * j / n - 1.0, 2.0 * (j + 1) / n - 1.0);
}

float cubeTexelSolidAngleAt(glm::vec3 d, float n) {
  const glm::vec3 a = glm::abs(d);
  const float ma = std::max(a.x, std::max(a.y, a.z));
  const float q = glm::dot(d, d) / (ma * ma);
  return (4.0f / (n * n)) / (q * std::sqrt(q));
}

glm::vec2 cubeFacesDirToUv(glm::vec3 d) {
  const FaceCoord f = cubeDirToFace(d);
  // s = 1 would be the next face's s = 0 in the atlas: stay on this face.
  return {(float(f.face) + std::min(f.st.x, 1.0f - 1e-6f)) / 6.0f, f.st.y};
}

bool cubeFacesUvToDir(glm::vec2 uv, glm::vec3& d) {
  const float x = std::clamp(uv.x, 0.0f, 1.0f) * 6.0f;
  const int face = std::min(int(x), 5);
  d = glm::normalize(cubeFaceToDir(face, 2.0f * (x - face) - 1.0f, 2.0f * std::clamp(uv.y, 0.0f, 1.0f) - 1.0f));
  return true;
}

// Cross cells (column, row) of each face in the 4 x 3 grid.
static constexpr int kCrossCell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};

glm::vec2 cubeCrossDirToUv(glm::vec3 d) {
  const FaceCoord f = cubeDirToFace(d);
  const glm::vec2 st = glm::min(f.st, glm::vec2(1.0f - 1e-6f));  // stay inside the face's cell
  return {(kCrossCell[f.face][0] + st.x) / 4.0f, (kCrossCell[f.face][1] + st.y) / 3.0f};
}

double cubeCrossTexelSolidAngle(int i, int j, int w, int) {
  const int n = w / 4;
  for (int f = 0; f < 6; ++f)
    if (kCrossCell[f][0] == i / n && kCrossCell[f][1] == j / n) return cubeTexelSolidAngle(i % n, j % n, n);
  return 0.0;  // an empty cell
}

bool cubeCrossUvToDir(glm::vec2 uv, glm::vec3& d) {
  const float x = uv.x * 4.0f, y = uv.y * 3.0f;
  const int cx = std::clamp(int(x), 0, 3), cy = std::clamp(int(y), 0, 2);
  for (int f = 0; f < 6; ++f)
    if (kCrossCell[f][0] == cx && kCrossCell[f][1] == cy) {
      d = glm::normalize(cubeFaceToDir(f, 2.0f * (x - cx) - 1.0f, 2.0f * (y - cy) - 1.0f));
      return true;
    }
  return false;  // an empty cell of the cross
}

}  // namespace shadelab::mapping
