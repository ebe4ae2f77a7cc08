// SPDX-License-Identifier: MIT
//
// The pixel cache (InterpOptions::reusePixels; SPEC 8, beyond the paper). An edit in the
// studio is made while the camera stands still, and most of the image does not depend on
// it. Each pixel of a frame keeps its radiance and what that radiance depends on: where
// its eye ray hit (and which object); for a traced pixel, which lights were lit and which
// blocked at the hit, each light's part for a unit colour (through the reflectances of its
// whole ray tree), and, when it has reflected or refracted rays, the hits of that tree (up
// to PixelTree::kNodes; a larger tree is redone on any edit); for an interpolated pixel,
// its cell. What an edit keeps of it is in interp_pixels_edit.cpp. A frame from the same
// camera takes the kept pixels as they are (a relit or reshaded one is shaded again at
// its hit, relightPixel) and renders only the others; a camera move starts afresh.
#include <algorithm>
#include <cmath>
#include <limits>

#include "interp/error_metric.h"
#include "interp/eye_directions.h"
#include "interp/float_segments.h"
#include "interp/interp_renderer.h"

namespace irt {
namespace {

/// A light's part as a record keeps it: its specular term and diffuse weight when lit, 0
/// otherwise; none when a float cannot hold them (fitsFloats, keptAsFloats).
std::optional<PixelLightPart> keptPart(const ShadeRecord::LightRecord& light, bool lit) {
    if (!lit)
        return PixelLightPart{};
    if (!fitsFloats(light.specular) || !keptAsFloats(Vec3(light.diffuse)))
        return std::nullopt;
    return PixelLightPart{toFloats(light.specular), float(light.diffuse)};
}

}  // namespace

// The light parts count by their size: the room kept for one more light is not touched
// until a light is added, so not backed by memory.
std::size_t InterpRenderer::PixelCache::bytes() const {
    return records.capacity() * sizeof(PixelRecord) + cells.capacity() * sizeof(const Cell*) +
           units.size() * sizeof(PixelLightPart) + local.capacity() * sizeof(LocalHit) +
           trees.capacity() * sizeof(PixelTree) +
           std::size_t(image.width()) * image.height() * sizeof(glm::vec3);
}

bool InterpRenderer::pixelCacheMatches(const Camera& camera) const {
    return pixels_.valid && sameCameraAsCache(camera);
}

bool InterpRenderer::sameCameraAsCache(const Camera& camera) const {
    if (camera.width() != pixels_.width || camera.height() != pixels_.height ||
        camera.eye() != pixels_.eye)
        return false;
    const EyeDirections d(camera);
    return d.d00 == pixels_.d00 && d.dx == pixels_.dx && d.dy == pixels_.dy;
}

void InterpRenderer::recordTraced(const ShadeRecord& sr, const Hit& hit, const Color& radiance,
                                  PixelRecord* r, PixelLightPart* units) {
    r->reset();
    r->object = hit.object;
    r->p = toFloats(hit.surface.p);
    r->path = std::uint8_t(PixelPath::Slow);
    r->kind = PixelRecord::Traced;
    const int lights = int(scene_->lights().size());
    if (lights > kMaxPixelLights)
        return;
    auto lightBits = [](const ShadeRecord& n, ShadeRecord::LightStatus status) {
        std::uint8_t bits = 0;
        for (size_t l = 0; l < n.lights.size(); ++l)
            if (n.lights[l].status == status)
                bits |= std::uint8_t(1u << l);
        return bits;
    };
    r->lit = lightBits(sr, ShadeRecord::LightStatus::Lit);
    r->blocked = lightBits(sr, ShadeRecord::LightStatus::Blocked);
    // The hits after the eye ray's, depth first; a tree too large to keep stays Traced.
    PixelTree tree;
    auto add = [&](auto& self, const ShadeRecord& n, int parent) -> bool {
        for (const ShadeRecord* child : {n.refracted.get(), n.reflected.get()}) {
            if (!child)
                continue;
            if (tree.count == PixelTree::kNodes)
                return false;
            const int k = tree.count++;
            PixelTree::Node& node = tree.nodes[size_t(k)];
            node.parent = std::int8_t(parent);
            node.object = child->object;
            if (child->object < 0)
                continue;
            node.p = toFloats(child->p);
            node.lights = std::uint8_t(lightBits(*child, ShadeRecord::LightStatus::Lit) |
                                       lightBits(*child, ShadeRecord::LightStatus::Blocked));
            if (!self(self, *child, k))
                return false;
        }
        return true;
    };
    if (!add(add, sr, -1))
        return;
    if (tree.count == 0) {
        // Its terms as the tracer had them: ρ_d, and each lit light's diffuse weight and
        // specular term, from which any colours sum afresh (recordedRadiance). A term that a
        // float cannot hold stays Traced.
        const Color rho = diffuseReflectance(*scene_, hit.material, hit.surface.uv);
        if (!keptAsFloats(rho))
            return;
        r->rho = toFloats(rho);
        for (int l = 0; l < lights; ++l) {
            const std::optional<PixelLightPart> part =
                keptPart(sr.lights[size_t(l)], r->lit >> l & 1u);
            if (!part)
                return;
            units[l] = *part;
        }
        r->kind = PixelRecord::Local;
        r->material = hit.material <= INT16_MAX ? std::int16_t(hit.material) : std::int16_t(-1);
        pixels_.local[size_t(r - pixels_.records.data())] = {hit.surface.p, hit.surface.n,
                                                             hit.surface.uv};
        return;
    }
    // Linear in each light's colour, through the reflectances of the whole tree: the rest
    // is what is left, by difference.
    const std::vector<Color> unit = unitRadianceByLight(sr, *scene_);
    Color rest = radiance;
    Color size = glm::abs(radiance);  // what rest is computed from (PixelRecord::scale)
    for (int l = 0; l < lights; ++l) {
        const Color u = size_t(l) < unit.size() ? unit[size_t(l)] : Color(0.0);
        if (!fitsFloats(u))
            return;  // stays Traced
        units[l] = {toFloats(u), 0.0f};
        rest -= scene_->lights()[size_t(l)].color * u;
        size += scene_->lights()[size_t(l)].color * glm::abs(u);
    }
    // The rest is at most the size, which scaleOf keeps within a float's range; below a
    // float's, what it loses is no part of any bound.
    const std::optional<std::array<std::int8_t, 3>> scale = scaleOf(size);
    if (!scale)
        return;
    r->rest = toFloats(glm::max(rest, Color(0.0)));
    r->scale = *scale;
    // The slot first: if taking one throws, the pixel stays Traced (redone on any edit).
    if (r->tree == 0)
        r->tree = std::uint32_t(pixels_.trees.push_back(tree) - pixels_.trees.begin()) + 1;
    else
        pixels_.trees[r->tree - 1] = tree;
    r->kind = PixelRecord::Tree;
}

void InterpRenderer::recordInterpolated(int object, int fp, const Interpolant& in, const Vec3& p,
                                        PixelRecord* r) {
    r->reset();
    r->kind = PixelRecord::Interpolated;
    r->object = object;
    r->fp = std::uint8_t(fp);
    r->revision = in.revision;
    r->bound = float(in.bound);
    r->p = toFloats(p);
}

bool InterpRenderer::reusePixel(const Camera& camera, int i, int j, Color* radiance,
                                PixelInfo& info, const Cell** used, const Cell** touched,
                                RayCounts& counts) {
    const size_t p = size_t(j) * size_t(pixels_.width) + size_t(i);
    PixelRecord& r = pixels_.records[p];
    if (r.dirty)
        return false;
    info.path = PixelPath(r.path);
    info.reason = SlowReason(r.reason);
    info.detail = r.detail;
    info.object = r.object;
    if (r.relight || r.reshade)
        return relightPixel(camera, i, j, radiance, counts);
    if (r.kind != PixelRecord::Interpolated) {
        *radiance = Color(pixels_.image.at(i, j));
        return true;
    }
    // Whether the interpolant is still there, and unchanged, was settled by the edit
    // (invalidatePixels); with no edit since, it is as the last frame left it.
    const Cell* cell = pixels_.cells[p];
    if (r.reinterpolate) {
        const Interpolant* in = cell->payload();
        const FacePair& fp = trees_[size_t(r.object)]->trees[r.fp]->facePair();
        const Ray ray = camera.eyeRay(i, j);
        const std::optional<Vec2> uv = in->uvAlong(ray.origin, ray.dir);
        if (!uv)
            return false;
        *radiance = in->at(cell->corner(0), cell->corner(15), toCoords(fp, ray), *uv);
        r.revision = in->revision;
        r.reinterpolate = false;
        r.bound = float(in->bound);
    } else {
        *radiance = Color(pixels_.image.at(i, j));
    }
    info.bound = r.bound;
    *used = cell;
    // Neighbours share cells: touch each once per run (SPEC 7 keeps what a frame used).
    if (*touched != cell) {
        cell->touch(frame_);
        *touched = cell;
    }
    return true;
}

bool InterpRenderer::relightPixel(const Camera& camera, int i, int j, Color* radiance,
                                  RayCounts& counts) {
    const size_t p = size_t(j) * size_t(pixels_.width) + size_t(i);
    PixelRecord& r = pixels_.records[p];
    if (r.material < 0)
        return false;
    // No geometry the eye segment meets changed (the pixel would be dirty), so its eye ray
    // hits where it did: shade there as WhittedTracer::shade does, the normal facing the ray.
    const LocalHit& at = pixels_.local[p];
    const Vec3 I = glm::normalize(camera.eyeRay(i, j).dir);
    const Vec3 N = glm::dot(at.n, I) < 0.0 ? at.n : -at.n;
    const Color diffuse = diffuseReflectance(*scene_, r.material, at.uv);
    PixelLightPart* parts =
        pixels_.lights > 0 ? &pixels_.units[p * size_t(pixels_.lights)] : nullptr;
    if (r.reshade) {
        if (!keptAsFloats(diffuse))
            return false;
        r.rho = toFloats(diffuse);  // a new material: its ρ_d too
    }
    for (int l = 0; l < pixels_.lights; ++l) {
        const std::uint8_t bit = std::uint8_t(1u << l);
        // A moved light: its shadow ray again. A new material: each lit light's terms, its
        // shadow ray as it was.
        const bool moved = r.relight & bit;
        if (moved || (r.reshade && (r.lit & bit))) {
            WhittedTracer::LightTerm term;
            ShadeRecord::LightRecord light;
            tracer_->shadeLight(at.p, r.material, I, N, size_t(l), diffuse, counts, &term, &light,
                                !moved);
            const bool lit = light.status == ShadeRecord::LightStatus::Lit;
            const std::optional<PixelLightPart> part = keptPart(light, lit);
            if (!part)
                return false;  // traced again, and recorded as it can be
            parts[l] = *part;
            r.lit = std::uint8_t(lit ? r.lit | bit : r.lit & ~bit);
            const bool blocked = light.status == ShadeRecord::LightStatus::Blocked;
            r.blocked = std::uint8_t(blocked ? r.blocked | bit : r.blocked & ~bit);
        }
    }
    r.relight = 0;
    r.reshade = false;
    const Color c = recordedRadiance(*scene_, r, parts, pixels_.lights);
    pixels_.image.at(i, j) = toPixel(c);
    *radiance = c;
    return true;
}

std::optional<std::array<std::int8_t, 3>> scaleOf(const Color& size) {
    std::array<std::int8_t, 3> e{};
    for (int k = 0; k < 3; ++k) {
        if (!(size[k] < 0x1p126))  // NaN too
            return std::nullopt;
        // 2^(ilogb+1) > size: 2^e bounds the channel from above.
        e[size_t(k)] =
            size[k] < 0x1p-128 ? std::int8_t(-128) : std::int8_t(std::ilogb(size[k]) + 1);
    }
    return e;
}

bool keptWithin(const PixelRecord& r, const Color& radiance) {
    for (int k = 0; k < 3; ++k)
        if (std::ldexp(1.0, r.scale[size_t(k)]) > kKeptRange * std::max(radiance[k], kTau))
            return false;
    return true;
}

bool fitsFloats(const Vec3& v) {
    for (int k = 0; k < 3; ++k)
        if (!(std::fabs(v[k]) <= double(std::numeric_limits<float>::max())))
            return false;
    return true;
}

bool keptAsFloats(const Vec3& v) {
    for (int k = 0; k < 3; ++k)
        if (v[k] != 0.0 && !(std::fabs(v[k]) >= double(std::numeric_limits<float>::min())))
            return false;
    return fitsFloats(v);
}

Color recordedRadiance(const Scene& scene, const PixelRecord& r, const PixelLightPart* parts,
                       int lights) {
    if (r.kind == PixelRecord::Local) {
        const Color rho = toVec(r.rho);
        Color c = scene.settings().ambient * rho;
        for (int l = 0; l < lights; ++l)
            c += scene.lights()[size_t(l)].color *
                 (rho * double(parts[l].diffuse) + toVec(parts[l].specular));
        return c;
    }
    Color c = toVec(r.rest);
    for (int l = 0; l < lights; ++l)
        c += scene.lights()[size_t(l)].color * toVec(parts[l].specular);
    return c;
}

bool InterpRenderer::resumPixel(const Scene& scene, const PixelRecord& r,
                                const PixelLightPart* parts, int lights, int i, int j) {
    const Color c = recordedRadiance(scene, r, parts, lights);
    // A Local pixel's terms are all afresh; a Tree pixel's rest holds rounding of its size.
    if (r.kind != PixelRecord::Local && !keptWithin(r, c))
        return false;
    pixels_.image.at(i, j) = toPixel(c);
    return true;
}

void InterpRenderer::setReusePixels(bool on) {
    options_.reusePixels = on;
    if (!on)
        pixels_ = PixelCache();
}

}  // namespace irt
