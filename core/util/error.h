// SPDX-License-Identifier: MIT
//
// The error types that core/ throws. app/ and ui/ catch them at their boundary and print or
// show them; nothing in core/ prints. Like pbrt's scene-file errors, a SceneError names the
// file, the place in it (a JSON path such as `objects[12].radius`, and the line and column
// where known) and says what was expected.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace irt {

/// Base of every error core/ throws on purpose.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A scene file (or a value inside one) that cannot be used.
class SceneError : public Error {
public:
    SceneError(std::filesystem::path file, std::string jsonPath, int line, int column,
               std::string message)
        : Error(format(file, jsonPath, line, column, message)),
          file_(std::move(file)),
          jsonPath_(std::move(jsonPath)),
          line_(line),
          column_(column),
          message_(std::move(message)) {}

    const std::filesystem::path& file() const { return file_; }
    const std::string& jsonPath() const { return jsonPath_; }  ///< empty for whole-file errors
    int line() const { return line_; }                         ///< 1-based, 0 when unknown
    int column() const { return column_; }                     ///< 1-based, 0 when unknown
    const std::string& message() const { return message_; }

    /// "FILE:LINE:COL: PATH: MESSAGE", leaving out the parts that are unknown.
    static std::string format(const std::filesystem::path& file, const std::string& jsonPath,
                              int line, int column, const std::string& message) {
        std::string s = file.empty() ? std::string("<scene>") : file.string();
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on ":" + to_string().
        if (line > 0) {
            s += ':';
            s += std::to_string(line);
            if (column > 0) {
                s += ':';
                s += std::to_string(column);
            }
        }
        s += ": ";
        if (!jsonPath.empty())
            s += jsonPath + ": ";
        return s + message;
    }

private:
    std::filesystem::path file_;
    std::string jsonPath_;
    int line_ = 0;
    int column_ = 0;
    std::string message_;
};

/// Reading or writing an image failed (named file, reason from OpenImageIO).
class ImageError : public Error {
public:
    using Error::Error;
};

}  // namespace irt
