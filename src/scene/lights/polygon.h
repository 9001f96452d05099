// The polygon light's geometry and exact irradiance, which the rect kind (a polygon of four
// corners) and the polygon techniques share. GLSL twin: glsl/scene/lights/polygon.glsl.
#pragma once
#include <vector>

#include "scene/lights.h"

namespace shadelab {

// The part of the convex polygon on the side n.(x - p) >= 0 of the plane through p (Sutherland
// & Hodgman 1974, one plane): the horizon clip, which may turn a quad into a pentagon.
std::vector<glm::dvec3> clipToHorizon(const std::vector<glm::dvec3>& polygon, glm::dvec3 p, glm::dvec3 n);

// Irradiance / L at p with normal n from a uniform polygon (its vertices in order), clipped to
// the horizon exactly (Lambert 1760; Arvo 1995, "Applications of irradiance tensors"):
// E/L = (1/2) |sum_i theta_i n.(v_i x v_i+1)/|v_i x v_i+1||, v_i the unit vectors from p, theta_i
// the angle between them (atan2 of |cross| and dot: accurate for small edges, unlike acos).
// Both faces lit; the caller decides whether p sees the lit one.
double polygonIrradiance(const std::vector<glm::dvec3>& vertices, glm::dvec3 p, glm::dvec3 n);

// polygonIrradiance for a rect or polygon light, 0 when p is behind a one-sided light.
double polygonLightIrradiance(const Light& L, glm::dvec3 p, glm::dvec3 n);

// The shared twins of glsl/scene/lights/polygon.glsl (rect and polygon kinds).
glm::vec3 polygonCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l);
bool polygonIntersect(const Light& L, glm::vec3 ro, glm::vec3 rd, float& t, glm::vec3& radiance);
glm::dvec3 polygonIntegrate(const Light& L, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule, LightIntegrand f,
                            const void* ctx);
// LightKindSpec::arc for a convex polygon: the directions inside every edge's plane through p.
bool polygonArc(const Light& L, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& rho0, double& rho1);
// A polygon light's derived geometry from its vertices: centre (area centroid), normal
// ((v1 - v0) x (v2 - v0), the lit side), radius (of the disc of the same area).
void derivePolygonGeometry(Light& L);

}  // namespace shadelab
