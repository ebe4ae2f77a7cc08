// SPDX-License-Identifier: MIT
#include "viewport/navigation.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace irt::ui {
namespace {

constexpr double kDegPerPixel = 0.3;

/// v turned by `angle` radians about the unit axis k (Rodrigues).
Vec3 rotate(const Vec3& v, double angle, const Vec3& k) {
    const double c = std::cos(angle), s = std::sin(angle);
    return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
}

Vec3 safeUp(const CameraDesc& c) {
    const double len = glm::length(c.up);
    return len > 0.0 ? c.up / len : Vec3(0.0, 1.0, 0.0);
}

/// Rotates `offset` by yaw about `up` and pitch about the axis right of it, keeping it at
/// least a degree from ±up.
Vec3 turn(const Vec3& offset, const Vec3& up, double yawDeg, double pitchDeg) {
    const double r = glm::length(offset);
    if (!(r > 0.0))
        return offset;
    Vec3 d = rotate(offset / r, glm::radians(yawDeg), up);
    const double polar = std::acos(std::clamp(glm::dot(d, up), -1.0, 1.0));  // angle from +up
    const double target =
        std::clamp(polar + glm::radians(pitchDeg), glm::radians(1.0), glm::radians(179.0));
    Vec3 right = glm::cross(up, d);
    if (glm::length(right) < 1e-12)
        right = glm::cross(up, std::abs(up.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 0, 1));
    right = glm::normalize(right);
    d = rotate(d, target - polar, right);
    return d * r;
}

}  // namespace

CameraDesc orbit(const CameraDesc& c, double dx, double dy, double speed) {
    CameraDesc out = c;
    // Dragging right turns the scene right: the eye moves left about the target.
    out.eye = c.target + turn(c.eye - c.target, safeUp(c), -dx * kDegPerPixel * speed,
                              -dy * kDegPerPixel * speed);
    return out;
}

CameraDesc pan(const CameraDesc& c, double dx, double dy, int viewHeight, double speed) {
    const Vec3 w = c.eye - c.target;
    const double dist = glm::length(w);
    if (!(dist > 0.0) || viewHeight <= 0)
        return c;
    const Vec3 wn = w / dist;
    Vec3 u = glm::cross(safeUp(c), wn);
    if (glm::length(u) < 1e-12)
        return c;
    u = glm::normalize(u);
    const Vec3 v = glm::cross(wn, u);
    const double perPixel = 2.0 * dist * std::tan(glm::radians(c.fovYDeg) / 2.0) / viewHeight;
    const Vec3 delta = (-dx * u + dy * v) * perPixel * speed;
    CameraDesc out = c;
    out.eye += delta;
    out.target += delta;
    return out;
}

CameraDesc dolly(const CameraDesc& c, double steps, double speed) {
    const Vec3 w = c.eye - c.target;
    const double dist = glm::length(w);
    if (!(dist > 0.0))
        return c;
    const double next = std::max(dist * std::pow(0.85, steps * speed), 1e-4);
    CameraDesc out = c;
    out.eye = c.target + w * (next / dist);
    return out;
}

CameraDesc walk(const CameraDesc& c, double forward, double right, double up, double distance) {
    Vec3 f = c.target - c.eye;
    if (!(glm::length(f) > 0.0))
        return c;
    f = glm::normalize(f);
    const Vec3 upv = safeUp(c);
    Vec3 r = glm::cross(f, upv);
    r = glm::length(r) > 1e-12 ? glm::normalize(r) : Vec3(0.0);
    const Vec3 delta = (forward * f + right * r + up * upv) * distance;
    CameraDesc out = c;
    out.eye += delta;
    out.target += delta;
    return out;
}

CameraDesc look(const CameraDesc& c, double dx, double dy, double speed) {
    CameraDesc out = c;
    out.target = c.eye + turn(c.target - c.eye, safeUp(c), -dx * kDegPerPixel * speed,
                              dy * kDegPerPixel * speed);
    return out;
}

CameraDesc interpolateCamera(const CameraDesc& a, const CameraDesc& b, double t) {
    t = std::clamp(t, 0.0, 1.0);
    const double s = t * t * (3.0 - 2.0 * t);  // smoothstep: starts and ends at rest
    CameraDesc out;
    out.eye = glm::mix(a.eye, b.eye, s);
    out.target = glm::mix(a.target, b.target, s);
    const Vec3 up = glm::mix(safeUp(a), safeUp(b), s);
    out.up = glm::length(up) > 1e-9 ? glm::normalize(up) : safeUp(b);
    out.fovYDeg = a.fovYDeg + (b.fovYDeg - a.fovYDeg) * s;
    return out;
}

}  // namespace irt::ui
