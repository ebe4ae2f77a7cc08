// SPDX-License-Identifier: MIT
#include "render/camera.h"

#include <cmath>

#include "util/error.h"

namespace irt {

Camera::Camera(const CameraDesc& desc, int width, int height)
    : eye_(desc.eye), width_(width), height_(height) {
    if (width <= 0 || height <= 0)
        throw Error("camera: image size must be positive");
    const Vec3 back = desc.eye - desc.target;
    const Vec3 side = glm::cross(desc.up, back);
    if (glm::length(back) == 0.0 || glm::length(side) == 0.0)
        throw Error("camera: eye equals target, or up is parallel to the view direction");
    w_ = glm::normalize(back);
    u_ = glm::normalize(glm::cross(desc.up, w_));
    v_ = glm::cross(w_, u_);
    h_ = std::tan(0.5 * desc.fovYDeg * 3.14159265358979323846 / 180.0);
}

Ray Camera::eyeRay(double x, double y) const {
    const double aspect = double(width_) / double(height_);
    const double sx = (2.0 * x / width_ - 1.0) * h_ * aspect;
    const double sy = (1.0 - 2.0 * y / height_) * h_;
    return {eye_, glm::normalize(-w_ + sx * u_ + sy * v_)};
}

bool Camera::project(const Vec3& p, Vec2* pixel) const {
    const Vec3 d = p - eye_;
    const double depth = -glm::dot(d, w_);
    if (!(depth > 0.0))
        return false;
    const double aspect = double(width_) / double(height_);
    const double sx = glm::dot(d, u_) / depth, sy = glm::dot(d, v_) / depth;
    *pixel = {(sx / (h_ * aspect) + 1.0) * 0.5 * width_, (1.0 - sy / h_) * 0.5 * height_};
    return true;
}

}  // namespace irt
