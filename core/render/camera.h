// SPDX-License-Identifier: MIT
//
// The pinhole camera of the scene format: pixel (i, j) counts i from the left and j from
// the top, and its eye ray goes through the pixel centre. With w = normalize(eye − target),
// u = normalize(up × w), v = w × u and h = tan(fov/2), the direction is
//   normalize(−w + u·(2(i+½)/W − 1)·h·W/H + v·(1 − 2(j+½)/H)·h).
#pragma once

#include "geometry/ray.h"
#include "scene/description.h"

namespace irt {

class Camera {
public:
    Camera(const CameraDesc& desc, int width, int height);

    /// The eye ray through the centre of pixel (i, j), with a unit direction.
    Ray eyeRay(int i, int j) const { return eyeRay(i + 0.5, j + 0.5); }
    /// The eye ray through the image point (x, y) in pixels (x right, y down).
    Ray eyeRay(double x, double y) const;

    /// The image point (x right, y down, in pixels) that world point p projects to, and
    /// whether p is in front of the camera (false: the returned point is meaningless).
    bool project(const Vec3& p, Vec2* pixel) const;

    const Vec3& eye() const { return eye_; }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    Vec3 eye_, u_, v_, w_;
    double h_ = 1.0;
    int width_ = 1, height_ = 1;
};

}  // namespace irt
