// SPDX-License-Identifier: MIT
//
// The viewport's camera motions: orbit keeps the distance to the target and never flips
// over the pole, pan moves eye and target together, dolly approaches, walk and look move
// first-person, and the fly-to interpolation starts and ends where asked.
#include "viewport/navigation.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <QTest>

using namespace irt;
using namespace irt::ui;

namespace {
CameraDesc start() {
    CameraDesc c;
    c.eye = {0.0, 0.6, 4.2};
    c.target = {0.0, 0.0, 0.0};
    return c;
}
bool near(const Vec3& a, const Vec3& b, double tol = 1e-9) {
    return glm::length(a - b) < tol;
}
}  // namespace

class ViewportNavigationTest : public QObject {
    Q_OBJECT

private Q_SLOTS:
    void orbitKeepsDistanceAndTarget() {
        const CameraDesc c = start();
        const CameraDesc o = orbit(c, 120, 40, 1.0);
        QVERIFY(near(o.target, c.target));
        QVERIFY(std::abs(glm::length(o.eye - o.target) - glm::length(c.eye - c.target)) < 1e-9);
        QVERIFY(!near(o.eye, c.eye, 1e-3));
        // Dragging right moves the eye to the left (−x seen from +z) about the target.
        QVERIFY(orbit(c, 50, 0, 1.0).eye.x < 0.0);
    }

    void orbitStopsShortOfThePole() {
        CameraDesc c = start();
        for (int k = 0; k < 200; ++k) c = orbit(c, 0, 100, 1.0);
        const Vec3 d = glm::normalize(c.eye - c.target);
        QVERIFY(std::abs(glm::dot(d, Vec3(0, 1, 0))) < std::cos(glm::radians(0.5)));
    }

    void panMovesEyeAndTargetTogether() {
        const CameraDesc c = start();
        const CameraDesc p = pan(c, 30, -10, 480, 1.0);
        QVERIFY(near(p.eye - c.eye, p.target - c.target));
        QVERIFY(p.target.x < 0.0);  // dragging right slides the scene right: target moves left
        QVERIFY(std::abs(glm::dot(p.target - c.target, glm::normalize(c.eye - c.target))) < 1e-9);
    }

    void dollyApproachesAndRetreats() {
        const CameraDesc c = start();
        const double d = glm::length(c.eye - c.target);
        QVERIFY(glm::length(dolly(c, 1, 1.0).eye - c.target) < d);
        QVERIFY(glm::length(dolly(c, -1, 1.0).eye - c.target) > d);
        QVERIFY(glm::length(dolly(c, 1000, 1.0).eye - c.target) > 0.0);  // never reaches it
    }

    void walkAndLook() {
        const CameraDesc c = start();
        const CameraDesc w = walk(c, 1, 0, 0, 0.5);
        QVERIFY(std::abs(glm::length(w.eye - c.eye) - 0.5) < 1e-9);
        QVERIFY(glm::length(w.eye - c.target) < glm::length(c.eye - c.target));
        QVERIFY(near(w.eye - c.eye, w.target - c.target));
        const CameraDesc l = look(c, 40, 0, 1.0);
        QVERIFY(near(l.eye, c.eye));
        QVERIFY(!near(l.target, c.target, 1e-3));
    }

    void flyToEndpoints() {
        const CameraDesc a = start();
        CameraDesc b = a;
        b.eye = {3, 1, 0};
        b.fovYDeg = 30;
        QVERIFY(near(interpolateCamera(a, b, 0.0).eye, a.eye));
        QVERIFY(near(interpolateCamera(a, b, 1.0).eye, b.eye));
        QCOMPARE(interpolateCamera(a, b, 1.0).fovYDeg, 30.0);
        const CameraDesc m = interpolateCamera(a, b, 0.5);
        QVERIFY(!near(m.eye, a.eye, 1e-3) && !near(m.eye, b.eye, 1e-3));
    }
};

QTEST_MAIN(ViewportNavigationTest)
#include "viewport_navigation_test.moc"
