// SPDX-License-Identifier: MIT
//
// The analytic primitives of SPEC 1 (sphere, box, cylinder, cone, disk, convex polygon),
// each with its fixed set of smooth faces and an affine transform, and CSG union and
// intersection over them.
//
// Face indices (the contract other modules and the linetrees rely on):
//   sphere   0 surface
//   box      0 −x, 1 +x, 2 −y, 3 +y, 4 −z, 5 +z
//   cylinder 0 side, 1 cap at `base`, 2 cap at `top`
//   cone     0 side, 1 cap at `base`, 2 cap at `top` (truncated cones only)
//   disk     0
//   polygon  0
// A CSG tree's faces are its leaves' faces, numbered leaf by leaf in depth-first order
// (faceOffset of a leaf + the leaf's own face index).
//
// Texture coordinates (u,v) ∈ [0,1]², v = 0 at the image's bottom row:
//   sphere: u = longitude around the local y axis, v = latitude from the −y pole;
//   box: the face's two other axes over the box extent (±x: (z,y), ±y: (x,z), ±z: (x,y));
//   cylinder/cone side: u = angle around the axis, v = height from base to top;
//   caps and disks: planar, ((x/r+1)/2, (y/r+1)/2) in the local frame;
//   polygon: u along v0→v1, v perpendicular to it in the plane, over the polygon's extent.
//
// Intersection works in two steps so the renderer pays for normals and (u,v) only once:
// intersect() finds t and the face; finishHit() fills in the point, normal and (u,v).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "geometry/face_geometry.h"
#include "geometry/ray.h"
#include "geometry/transform.h"
#include "scene/description.h"

namespace irt {

namespace detail {
struct LineSpan;
}

/// A hit on a surface. intersect() fills t and face (and the private fields it needs);
/// finishHit() fills the rest.
struct SurfaceHit {
    double t = kInfinity;
    int face = -1;  ///< face index within the object (a primitive or a whole CSG tree)
    int leaf = -1;  ///< for CSG: which leaf primitive was hit (depth-first index), else 0
    Vec3 p{0.0};    ///< world-space hit point
    Vec3 n{0.0};    ///< world-space unit normal; outward for solids, the plane normal
                    ///< (as given) for disks and polygons
    Vec2 uv{0.0};
};

/// One interval of a ray inside a solid: entered at t0 through face0, left at t1 through
/// face1 (t0 may be negative when the origin is inside).
struct SolidSpan {
    double t0 = 0.0;
    double t1 = 0.0;
    int face0 = -1;
    int face1 = -1;
    int leaf0 = 0;  ///< CSG leaf of face0 / face1
    int leaf1 = 0;
};

class Shape {
public:
    enum class Kind { Sphere, Box, Cylinder, Cone, Disk, Polygon };

    /// Builds the primitive for `desc` (a primitive alternative of ShapeDesc) placed by
    /// objectToWorld. Throws irt::Error for a CsgDesc/GroupDesc or a degenerate shape.
    static Shape make(const ShapeDesc& desc, const Transform& objectToWorld);

    Kind kind() const { return kind_; }
    int faceCount() const;
    bool isSolid() const { return kind_ != Kind::Disk && kind_ != Kind::Polygon; }
    Bounds3 worldBounds() const;

    /// Nearest hit with tmin < t < tmax. Fills hit->t, hit->face (hit->leaf = 0).
    bool intersect(const Ray& worldRay, double tmin, double tmax, SurfaceHit* hit) const;
    /// Whether any hit with tmin < t < tmax exists (shadow rays).
    bool occluded(const Ray& worldRay, double tmin, double tmax) const;
    /// Solids only: the span of the whole line origin + t·dir inside the (convex) solid.
    bool span(const Ray& worldRay, SolidSpan* span) const;
    /// Fills p, n (unit, world space) and uv for a hit that intersect() or span() found.
    void finishHit(const Ray& worldRay, SurfaceHit* hit) const;
    /// The world shape of `face` (geometry/face_geometry.h): a convex polygon, a round disk
    /// or a round sphere, and for curved sides and for ellipses and ellipsoids made by
    /// non-uniform transforms the local quadric and its transform; nullopt for a face
    /// index out of range.
    std::optional<FaceGeometry> faceGeometry(int face) const;

private:
    void makePolygon(const std::vector<Vec3>& vertices, const Transform& objectToWorld);
    /// Span of the local line o + t·d inside the solid (false for disks and polygons).
    bool localSpan(const Vec3& o, const Vec3& d, detail::LineSpan* s) const;

    Kind kind_ = Kind::Sphere;
    Transform toWorld_;          ///< canonical (local) space → world
    std::vector<Vec3> polygon_;  ///< Polygon: vertices in local space (plane z = 0)
    double param_ = 0.0;         ///< Cone: top radius / base radius in canonical space
    Bounds3 box_;                ///< Box: local bounds; Polygon: (u,v) extent
};

/// CSG union/intersection over solids (primitives or nested CSG nodes), SPEC 1. Children
/// must be solids: disks and polygons have no inside and are refused by the loader.
class CsgTree {
public:
    /// Builds from a CSG ObjectDesc; `objectToWorld` places the whole tree. The transforms
    /// of nested children compose with it. Leaves are numbered depth-first.
    static CsgTree make(const ObjectDesc& csg, const Transform& objectToWorld);

    int faceCount() const { return faceCount_; }
    int leafCount() const { return static_cast<int>(leaves_.size()); }
    const Shape& leaf(int i) const { return leaves_[i]; }
    int leafFaceOffset(int i) const { return faceOffset_[i]; }
    /// The ObjectDesc of leaf i, for its material (nullptr-free: valid while `csg` lives is
    /// NOT required; the tree stores leaf material names itself).
    const std::string& leafMaterial(int i) const { return leafMaterial_[i]; }
    Bounds3 worldBounds() const { return bounds_; }
    /// Boxes whose union holds the solid, tighter than worldBounds(): a union's boxes are
    /// its children's, an intersection's are those of its child with the fewest, each cut
    /// to the other children's bounds. Leaves contribute their worldBounds(). Never empty.
    std::vector<Bounds3> coverBoxes() const;
    /// The convex parts of the solid that lie in it whole: the leaves and intersections of
    /// convex parts reached from the root through unions only (none when the root is an
    /// intersection of a non-convex child). Node indices, for partChord.
    const std::vector<int>& convexParts() const { return convexParts_; }
    /// The longest stretch of the line worldRay(t), tmin < t < tmax, inside convex part
    /// `part` (a node of convexParts()); 0 if it misses.
    double partChord(int part, const Ray& worldRay, double tmin, double tmax) const;

    /// Nearest boundary crossing of the CSG solid with tmin < t < tmax: hit->face is the
    /// tree-wide face index, hit->leaf the leaf primitive.
    bool intersect(const Ray& worldRay, double tmin, double tmax, SurfaceHit* hit) const;
    bool occluded(const Ray& worldRay, double tmin, double tmax) const;
    /// Fills p, n (unit, outward from the CSG solid) and uv.
    void finishHit(const Ray& worldRay, SurfaceHit* hit) const;

private:
    class SpanStack;
    /// Adds obj (placed by toWorld) and its subtree; returns the subtree's world bounds.
    Bounds3 addNode(const ObjectDesc& obj, const Transform& toWorld, const std::string& inherited);
    /// The cover of `node`'s subtree (coverBoxes()), with the subtree's bounds in *bounds.
    std::vector<Bounds3> cover(int node, Bounds3* bounds) const;
    /// Whether node's solid is convex (a leaf, or an intersection of convex nodes).
    bool isConvex(int node) const;
    /// Appends to convexParts_ the convex nodes reached from node through unions only.
    void findConvexParts(int node);
    /// Appends the sorted, disjoint spans of `node` along the ray to s.
    void evaluate(int node, const Ray& ray, SpanStack& s) const;

    struct Node {
        CsgOp op = CsgOp::Union;
        int leaf = -1;  ///< >= 0 for a leaf
        std::vector<int> children;
    };
    std::vector<Node> nodes_;  ///< nodes_[0] is the root
    std::vector<Shape> leaves_;
    std::vector<int> faceOffset_;
    std::vector<std::string> leafMaterial_;
    int faceCount_ = 0;
    Bounds3 bounds_;
    std::vector<int> convexParts_;
};

}  // namespace irt
