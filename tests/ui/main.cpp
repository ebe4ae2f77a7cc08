// SPDX-License-Identifier: MIT
//
// The studio tests' main: one QApplication for the whole run, on the offscreen platform
// unless the environment names another, so the tests need no display.
#include <gtest/gtest.h>

#include <QApplication>

int main(int argc, char** argv) {
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    QApplication::setOrganizationName("irt-tests");
    QApplication::setApplicationName("irt-studio-tests");
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
