// SPDX-License-Identifier: MIT
#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <embree3/rtcore.h>

#include "scene/json_locate.h"
#include "util/error.h"

namespace irt {
namespace {

/// RTCIntersectContext extended with the double-precision query (Embree's documented way
/// to pass per-ray data to user-geometry callbacks: the context pointer is handed back).
struct TraceContext {
    TraceContext(const std::vector<SceneObject>& o, const Ray& r, double lo, double hi, double s)
        : objects(&o), ray(r), tmin(lo), tmax(hi), shift(s) {
        rtcInitIntersectContext(&embree);
        best.t = hi;
    }
    RTCIntersectContext embree;  ///< first member: Embree hands back its address
    const std::vector<SceneObject>* objects;
    Ray ray;
    double tmin;
    double tmax;
    /// Embree's float ray starts at ray.at(shift): its t is the double ray's t − shift.
    double shift;
    SurfaceHit best;
    int bestObject = -1;
};

/// What the bounds callback pads by: some float steps at this magnitude.
struct BoundsContext {
    const std::vector<SceneObject>* objects = nullptr;
    double magnitude = 0.0;  ///< the largest |coordinate| of any object's bounds
};

/// The largest |coordinate| of b (b not empty).
double magnitudeOf(const Bounds3& b) {
    return std::max({std::abs(b.lo.x), std::abs(b.lo.y), std::abs(b.lo.z), std::abs(b.hi.x),
                     std::abs(b.hi.y), std::abs(b.hi.z)});
}

/// The pad of a box of diagonal `diagonal` when rays start within `magnitude` of the
/// origin (see boundsCallback).
double boxPad(double diagonal, double magnitude) {
    const double floatStep = double(std::numeric_limits<float>::epsilon()) * magnitude;
    return std::max(1e-6 * std::max(1.0, diagonal), 8.0 * floatStep);
}

/// Where r enters the closed box b: 0 when its origin is inside, +inf when it misses.
double entryInto(const Ray& r, const Bounds3& b) {
    double t0 = 0.0, t1 = kInfinity;
    for (int a = 0; a < 3; ++a) {
        if (r.dir[a] == 0.0) {
            if (r.origin[a] < b.lo[a] || r.origin[a] > b.hi[a])
                return kInfinity;
            continue;
        }
        const double inv = 1.0 / r.dir[a];
        double ta = (b.lo[a] - r.origin[a]) * inv, tb = (b.hi[a] - r.origin[a]) * inv;
        if (ta > tb)
            std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t0 <= t1 ? t0 : kInfinity;
}

float roundUp(double t) {
    const float f = static_cast<float>(t);
    return double(f) >= t ? f : std::nextafter(f, std::numeric_limits<float>::infinity());
}

bool intersectObject(const SceneObject& o, const Ray& r, double tmin, double tmax,
                     SurfaceHit* hit) {
    return std::visit([&](const auto& g) { return g.intersect(r, tmin, tmax, hit); }, o.geometry);
}

bool occludedObject(const SceneObject& o, const Ray& r, double tmin, double tmax) {
    return std::visit([&](const auto& g) { return g.occluded(r, tmin, tmax); }, o.geometry);
}

void boundsCallback(const RTCBoundsFunctionArguments* args) {
    const auto& ctx = *static_cast<const BoundsContext*>(args->geometryUserPtr);
    const Bounds3 b = (*ctx.objects)[args->primID].bounds();
    // Pad outward so that flat objects and float rounding never lose a hit. Traversal runs
    // on the ray rounded to floats, which can lie a float step (at the magnitude of its
    // origin and of the points it passes) off the double ray: for coordinates of 10^4 that
    // is 10^-3. Rays start no farther out than the objects do (Scene::traceShift moves a
    // farther origin in to where the ray meets them), so the pad is also some float steps
    // at the largest coordinate of any object. Otherwise a hit near a box's edge came and
    // went with the BVH's shape, and an edit far away could change base's pixel there
    // (EditRandom found this on attack_far_away.json).
    const double pad = boxPad(glm::length(b.diagonal()), std::max(magnitudeOf(b), ctx.magnitude));
    auto down = [](double v) {
        const float f = static_cast<float>(v);
        return double(f) <= v ? f : std::nextafter(f, -std::numeric_limits<float>::infinity());
    };
    args->bounds_o->lower_x = down(b.lo.x - pad);
    args->bounds_o->lower_y = down(b.lo.y - pad);
    args->bounds_o->lower_z = down(b.lo.z - pad);
    args->bounds_o->upper_x = roundUp(b.hi.x + pad);
    args->bounds_o->upper_y = roundUp(b.hi.y + pad);
    args->bounds_o->upper_z = roundUp(b.hi.z + pad);
}

void intersectCallback(const RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0])
        return;
    auto* ctx = reinterpret_cast<TraceContext*>(args->context);
    const SceneObject& o = (*ctx->objects)[args->primID];
    // Two surfaces at exactly the same distance (coplanar faces: a table top and the cap of
    // its leg) go to the lower object index. Otherwise the one the BVH happened to visit
    // first would win, and an edit that rebuilds the BVH, even far away, could flip the
    // pixel: the pixel cache would then keep the other one (EditRandom found this).
    const bool winsTies = ctx->bestObject >= 0 && int(args->primID) < ctx->bestObject;
    const double limit = winsTies ? std::nextafter(ctx->best.t, kInfinity) : ctx->best.t;
    SurfaceHit hit;
    if (!intersectObject(o, ctx->ray, ctx->tmin, limit, &hit))
        return;
    ctx->best = hit;
    ctx->bestObject = static_cast<int>(args->primID);
    auto* rayhit = reinterpret_cast<RTCRayHit*>(args->rayhit);
    rayhit->ray.tfar = roundUp(hit.t - ctx->shift);
    rayhit->hit.geomID = args->geomID;
    rayhit->hit.primID = args->primID;
}

void occludedCallback(const RTCOccludedFunctionNArguments* args) {
    if (!args->valid[0])
        return;
    auto* ctx = reinterpret_cast<TraceContext*>(args->context);
    const SceneObject& o = (*ctx->objects)[args->primID];
    if (occludedObject(o, ctx->ray, ctx->tmin, ctx->tmax)) {
        ctx->bestObject = static_cast<int>(args->primID);
        reinterpret_cast<RTCRay*>(args->ray)->tfar = -std::numeric_limits<float>::infinity();
    }
}

/// The float ray Embree traverses with, starting at r.at(shift) (see TraceContext).
RTCRay toEmbree(const Ray& r, double tmin, double tmax, double shift) {
    const Vec3 o = r.origin + shift * r.dir;
    RTCRay ray{};
    ray.org_x = float(o.x);
    ray.org_y = float(o.y);
    ray.org_z = float(o.z);
    ray.dir_x = float(r.dir.x);
    ray.dir_y = float(r.dir.y);
    ray.dir_z = float(r.dir.z);
    // The float ray only steers traversal; widen its window so rounding loses no node.
    ray.tnear = float(std::max(0.0, tmin * 0.5 - shift));
    ray.tfar =
        std::isinf(tmax) ? std::numeric_limits<float>::infinity() : roundUp(tmax * 1.0001 - shift);
    ray.mask = 0xFFFFFFFFu;
    ray.flags = 0;
    return ray;
}

/// Whether Embree may trace `r`: it asserts (and aborts the process) on a ray with a
/// non-finite or out-of-range origin or direction, or a NaN window. Such a ray comes only
/// from input at the edge of double range (an ior of 10^17 once gave a NaN direction);
/// it hits nothing, rather than ending the program.
bool traceable(const RTCRay& r) {
    constexpr float kLarge = 1.8e18f;  // Embree's FLT_LARGE (1.844e18)
    for (float v : {r.org_x, r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z})
        if (!(std::fabs(v) <= kLarge))
            return false;
    return !std::isnan(r.tnear) && !std::isnan(r.tfar);
}

std::string magnitudeText(double m) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", m);
    return buf;
}

Color checkColor(const Color& c) {
    return glm::max(c, Color(0.0));
}

}  // namespace

struct Scene::EmbreeState {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    BoundsContext bounds;
    /// Every object's padded box, padded once more: a ray that misses it hits nothing.
    Bounds3 traceBox;
    ~EmbreeState() {
        if (scene)
            rtcReleaseScene(scene);
        if (device)
            rtcReleaseDevice(device);
    }
};

int SceneObject::faceCount() const {
    return std::visit([](const auto& g) { return g.faceCount(); }, geometry);
}

Bounds3 SceneObject::bounds() const {
    return std::visit([](const auto& g) { return g.worldBounds(); }, geometry);
}

template <typename F>
auto Scene::located(const std::string& jsonPath, F&& build) const {
    try {
        return build();
    } catch (const SceneError&) {
        throw;
    } catch (const Error& e) {
        throw SceneError(sourceFile_, jsonPath, 0, 0, e.what());
    }
}

Scene::Scene(const SceneDescription& desc)
    : sourceFile_(desc.sourceFile), settings_(desc.settings) {
    std::map<std::string, int> textureIndex;
    for (const auto& [name, t] : desc.textures) {
        textureIndex[name] = static_cast<int>(textures_.size());
        textures_.push_back(located(JsonPath().key("textures").key(name).key("file").str(),
                                    [&] { return Texture::make(name, t); }));
    }
    std::map<std::string, int> materialIndex;
    for (const auto& [name, m] : desc.materials) {
        Material mat;
        mat.diffuse = checkColor(m.diffuse);
        mat.specular = checkColor(m.specular);
        mat.roughness = m.roughness;
        mat.reflect = checkColor(m.reflect);
        mat.transmit = checkColor(m.transmit);
        mat.ior = m.ior;
        if (!m.texture.empty()) {
            auto it = textureIndex.find(m.texture);
            if (it == textureIndex.end())
                throw Error("material '" + name + "' names unknown texture '" + m.texture + "'");
            mat.texture = it->second;
        }
        materialIndex[name] = static_cast<int>(materials_.size());
        materials_.push_back(mat);
    }
    for (size_t i = 0; i < desc.lights.size(); ++i) {
        const LightDesc& l = desc.lights[i];
        Light light;
        light.type = l.type;
        light.position = l.position;
        light.color = l.color;
        light.inverseSquare = l.falloff == LightDesc::Falloff::InverseSquare;
        if (l.type == LightDesc::Type::Directional) {
            if (glm::length(l.direction) == 0.0)
                throw SceneError(sourceFile_, "lights[" + std::to_string(i) + "].direction", 0, 0,
                                 "light '" + l.name + "' has a zero direction");
            light.toLight = -glm::normalize(l.direction);
        }
        lights_.push_back(light);
    }
    for (size_t i = 0; i < desc.objects.size(); ++i) {
        addObject(desc.objects[i], Transform(), "", "objects[" + std::to_string(i) + "]",
                  materialIndex);
    }
    for (const SceneObject& o : objects_) bounds_.extend(o.bounds());

    embree_ = std::make_unique<EmbreeState>();
    embree_->bounds.objects = &objects_;
    for (const SceneObject& o : objects_)
        if (const Bounds3 b = o.bounds(); !b.isEmpty())
            embree_->traceBox.extend(b);
    if (!embree_->traceBox.isEmpty()) {
        const double m = magnitudeOf(embree_->traceBox);
        embree_->bounds.magnitude = m;
        // Twice any object's pad: the float origin at the box's face still lies outside
        // every object's padded box.
        const double pad = 2.0 * boxPad(glm::length(embree_->traceBox.diagonal()), m);
        embree_->traceBox.lo -= Vec3(pad);
        embree_->traceBox.hi += Vec3(pad);
    }
    embree_->device = rtcNewDevice("verbose=0");
    if (!embree_->device)
        throw Error("Embree: cannot create a device");
    embree_->scene = rtcNewScene(embree_->device);
    rtcSetSceneBuildQuality(embree_->scene, RTC_BUILD_QUALITY_HIGH);
    // Robust traversal: no ray slips between the float boxes of neighbouring objects.
    rtcSetSceneFlags(embree_->scene, RTC_SCENE_FLAG_ROBUST);
    if (!objects_.empty()) {
        RTCGeometry geom = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(objects_.size()));
        // The bounds callback's geometryUserPtr is the geometry's user data.
        rtcSetGeometryUserData(geom, &embree_->bounds);
        rtcSetGeometryBoundsFunction(geom, boundsCallback, &embree_->bounds);
        rtcSetGeometryIntersectFunction(geom, intersectCallback);
        rtcSetGeometryOccludedFunction(geom, occludedCallback);
        rtcCommitGeometry(geom);
        rtcAttachGeometry(embree_->scene, geom);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(embree_->scene);
    if (rtcGetDeviceError(embree_->device) != RTC_ERROR_NONE)
        throw Error("Embree: building the BVH failed");
}

Scene::~Scene() = default;

void Scene::addObject(const ObjectDesc& obj, const Transform& parent, const std::string& material,
                      const std::string& path, const std::map<std::string, int>& materialIndex) {
    const Transform own =
        obj.transform
            ? located(path + ".transform", [&] { return Transform::fromDesc(*obj.transform); })
            : Transform();
    const Transform toWorld = obj.transform ? parent * own : parent;
    // Each group's scale is finite, but their product may not be: 1e-200 twice is 0, whose
    // object is nothing, and 1e200 twice is past a double.
    if (!toWorld.finite())
        throw SceneError(sourceFile_, path, 0, 0,
                         "the object's transform times its groups' scales it to nothing or "
                         "beyond what a double holds");
    const std::string mat = obj.material.empty() ? material : obj.material;
    auto resolve = [&](const std::string& name, const std::string& where) {
        auto it = materialIndex.find(name);
        if (it == materialIndex.end())
            throw Error(where + ": no material '" + name + "' (and none inherited)");
        return it->second;
    };
    if (obj.isGroup()) {
        for (size_t i = 0; i < obj.children.size(); ++i) {
            addObject(obj.children[i], toWorld, mat, path + ".children[" + std::to_string(i) + "]",
                      materialIndex);
        }
        return;
    }
    SceneObject so;
    so.name = obj.name.empty() ? path : obj.name;
    if (obj.isCsg()) {
        ObjectDesc root = obj;
        root.material = mat;
        root.transform.reset();
        CsgTree tree = located(path, [&] { return CsgTree::make(root, toWorld); });
        for (int i = 0; i < tree.leafCount(); ++i)
            so.materials.push_back(resolve(tree.leafMaterial(i), path));
        primitiveCount_ += tree.leafCount();
        so.geometry = std::move(tree);
    } else {
        so.geometry = located(path, [&] { return Shape::make(obj.shape, toWorld); });
        so.materials.push_back(resolve(mat, path));
        primitiveCount_ += 1;
    }
    if (const Bounds3 b = so.bounds(); !b.isEmpty()) {
        double m = 0.0;  // NaN (inf − inf in a transform) stays NaN: std::max would drop it
        for (int k = 0; k < 3; ++k)
            for (double v : {std::fabs(b.lo[k]), std::fabs(b.hi[k])})
                m = v > m || std::isnan(v) ? v : m;
        if (!(m <= kMaxCoordinate))
            throw SceneError(sourceFile_, path, 0, 0,
                             std::isnan(m)
                                 ? std::string("the object's coordinates overflow (its "
                                               "bounds are not numbers)")
                                 : "the object reaches coordinates of " + magnitudeText(m) +
                                       ", beyond the 1e15 that irt can trace");
    }
    objects_.push_back(std::move(so));
}

double Scene::traceShift(const Ray& ray, double tmax) const {
    // An origin outside every object moves in to where the ray meets their box, so that
    // the float ray is no farther off the double one than the boxes are padded for
    // (boundsCallback). An eye 10^5 away from unit objects otherwise missed hits near
    // their edges (BaseTracer.AnEyeFarBeyondTheObjectsMissesNoHitNearTheirEdges).
    const Bounds3& box = embree_->traceBox;
    if (box.contains(ray.origin))
        return 0.0;  // the eye inside the scene, and every secondary and shadow ray
    const double s = entryInto(ray, box);
    return s <= tmax ? s : kInfinity;
}

bool Scene::intersect(const Ray& ray, double tmin, double tmax, Hit* hit) const {
    if (objects_.empty())
        return false;
    const double shift = traceShift(ray, tmax);
    if (std::isinf(shift))
        return false;
    TraceContext ctx(objects_, ray, tmin, tmax, shift);
    RTCRayHit rh;
    rh.ray = toEmbree(ray, tmin, tmax, shift);
    if (!traceable(rh.ray))
        return false;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(embree_->scene, &ctx.embree, &rh);
    if (ctx.bestObject < 0)
        return false;
    const SceneObject& o = objects_[ctx.bestObject];
    hit->object = ctx.bestObject;
    hit->surface = ctx.best;
    hit->face = ctx.best.face;
    std::visit([&](const auto& g) { g.finishHit(ray, &hit->surface); }, o.geometry);
    hit->material = o.materials[o.isCsg() ? ctx.best.leaf : 0];
    return true;
}

int Scene::occluder(const Ray& ray, double tmin, double tmax) const {
    if (objects_.empty())
        return -1;
    const double shift = traceShift(ray, tmax);
    if (std::isinf(shift))
        return -1;
    TraceContext ctx(objects_, ray, tmin, tmax, shift);
    RTCRay r = toEmbree(ray, tmin, tmax, shift);
    if (!traceable(r))
        return -1;
    rtcOccluded1(embree_->scene, &ctx.embree, &r);
    return r.tfar < 0.0f ? ctx.bestObject : -1;
}

}  // namespace irt
