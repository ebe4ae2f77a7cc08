// SPDX-License-Identifier: MIT
//
// Core value types that travel through Qt signals, declared to Qt's meta-type system once
// for every widget of the studio (a second declaration would not compile).
#pragma once

#include <QMetaType>
#include <memory>

#include "image/image.h"
#include "scene/description.h"

Q_DECLARE_METATYPE(irt::CameraDesc)
Q_DECLARE_METATYPE(std::shared_ptr<const irt::Image>)
