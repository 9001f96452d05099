// One view of the classroom app: shows u_image in the viewport rectangle u_viewOrigin/u_viewSize
// (window pixels, GL's bottom-left origin). Linear radiance goes through the display transform;
// a false-colour map is already display RGB.
#include "common/display.glsl"

uniform sampler2D u_image;
uniform vec2 u_viewOrigin;
uniform vec2 u_viewSize;
uniform int u_linear;  // 1: radiance (display transform), 0: display RGB as is
uniform float u_exposure;
uniform int u_toneMap;

out vec4 fragColor;

void main() {
  vec2 uv = (gl_FragCoord.xy - u_viewOrigin) / u_viewSize;
  vec3 c = texture(u_image, uv).rgb;
  fragColor = vec4(u_linear == 1 ? displayTransform(c, u_exposure, u_toneMap) : clamp(c, 0.0, 1.0), 1.0);
}
