// SPDX-License-Identifier: MIT
#include "cli_common.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>

#include <oneapi/tbb/info.h>

#include "gl/id_buffer.h"
#include "interp/interp_renderer.h"
#include "interp/interp_stats.h"
#include "interp/verify.h"
#include "render/stats.h"
#include "scene/load.h"
#include "util/atomic_file.h"
#include "util/signals.h"

namespace irt::cli {
namespace {

CancelToken gInterrupt;
volatile std::sig_atomic_t gInterruptSignal = 0;  ///< the first signal caught (0: none)
static_assert(std::atomic<bool>::is_always_lock_free,
              "CancelToken::cancel() must be safe to call in a signal handler");
constexpr int kInterruptSignals[] = {SIGINT, SIGTERM};

extern "C" void onInterrupt(int signal) {
    // Only async-signal-safe calls: a lock-free store, write(2), signal(2); errno kept for
    // the code the signal interrupted.
    const int savedErrno = errno;
    gInterrupt.cancel();
    if (gInterruptSignal == 0)
        gInterruptSignal = signal;
    static const char message[] =
        "\nirt: interrupted; stopping after what is finished (again to quit at once)\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof message - 1);
    for (int s : kInterruptSignals) std::signal(s, SIG_DFL);  // the next one of either kills
    errno = savedErrno;
}

std::string emptyError(const std::string& text) {
    return text.empty() ? std::string("expected a value, got an empty string") : std::string();
}

}  // namespace

void stopOnInterrupt() {
    for (int signal : kInterruptSignals) catchUnlessIgnored(signal, onInterrupt);
}

const CancelToken& interruptToken() {
    return gInterrupt;
}

int interruptedStatus() {
    return 128 + (gInterruptSignal != 0 ? int(gInterruptSignal) : SIGINT);
}

std::unique_ptr<tbb::global_control> allowThreads(int threads) {
    if (threads <= tbb::info::default_concurrency())
        return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 std::size_t(threads));
}

std::string formatReal(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

namespace {

/// Reads all of `text` as a decimal number: no hexadecimal, octal or binary prefix, no hex
/// float, nothing after it (CLI11's own conversion takes 0x10 and 0x1p-3). std::errc() when
/// it is one, result_out_of_range when it lies beyond T, invalid_argument otherwise. Read,
/// `text` is rewritten as the number's shortest form, which CLI11 then converts: it reads a
/// leading 0 as octal, so that 010 would be taken as 8.
template <typename T>
std::errc parseDecimal(std::string& text, T* v) {
    const char* end = text.data() + text.size();
    auto [at, error] = std::from_chars(text.data(), end, *v);
    if (error != std::errc())
        return error;
    if (at != end)
        return std::errc::invalid_argument;
    char shortest[64];
    text.assign(shortest, std::to_chars(shortest, shortest + sizeof shortest, *v).ptr);
    return std::errc();
}

}  // namespace

CLI::Validator realRange(double lo, double hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) {
            const std::string given = text;
            double v = 0.0;
            const std::errc read = parseDecimal(text, &v);
            if (read == std::errc::invalid_argument || std::isnan(v))
                return "expected a number, got '" + given + "'";
            if (read != std::errc() || !(v >= lo && v <= hi))
                return "expected a number from " + formatReal(lo) + " to " + formatReal(hi) +
                       ", got '" + given + "'";
            return std::string();
        },
        CLI::Range(lo, hi).get_description());
}

CLI::Validator wholeRange(long lo, long hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) {
            const std::string given = text;
            long v = 0;
            if (parseDecimal(text, &v) != std::errc() || v < lo || v > hi)
                return "expected a whole number from " + std::to_string(lo) + " to " +
                       std::to_string(hi) + ", got '" + given + "'";
            return std::string();
        },
        CLI::Range(lo, hi).get_description());
}

CLI::Validator nonEmpty() {
    return CLI::Validator([](std::string& text) { return emptyError(text); }, "");
}

CLI::Validator outputPath() {
    return CLI::Validator(
        [](std::string& text) {
            if (!text.empty() && text.front() == '-')
                return "'" + text +
                       "' looks like a flag, not a file; for a file of that name, write ./" + text;
            return emptyError(text);
        },
        "");
}

void requireNotAnInput(const std::string& flag, const std::filesystem::path& out,
                       const std::vector<std::filesystem::path>& inputs) {
    std::error_code ec;
    for (const std::filesystem::path& in : inputs)
        if (std::filesystem::equivalent(out, in, ec))
            throw UsageError{flag + ": '" + out.string() + "' is the input file '" + in.string() +
                             "'; writing there would overwrite it"};
}

void requireDistinct(const std::string& flagA, const std::filesystem::path& a,
                     const std::string& flagB, const std::filesystem::path& b) {
    auto canonical = [](const std::filesystem::path& p) {
        std::error_code ec;
        std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
        return ec ? std::filesystem::absolute(p, ec).lexically_normal() : c;
    };
    if (canonical(a) == canonical(b))
        throw UsageError{flagA + " and " + flagB + " name the same file '" + a.string() + "'"};
}

std::string FrameFiles::name(int k) const {
    char number[32];
    std::snprintf(number, sizeof number, "%0*d", digits, k);
    return prefix + number;
}

bool FrameFiles::contains(const std::string& name) const {
    if (name.rfind(prefix, 0) != 0)
        return false;
    std::size_t end = prefix.size();
    while (end < name.size() && name[end] >= '0' && name[end] <= '9') ++end;
    const std::string digitsText = name.substr(prefix.size(), end - prefix.size());
    int k = 0;
    auto [at, error] = std::from_chars(digitsText.data(), digitsText.data() + digitsText.size(), k);
    if (digitsText.empty() || error != std::errc() || k < first || k > last)
        return false;
    return name.compare(0, end, this->name(k)) == 0 &&
           std::find(suffixes.begin(), suffixes.end(), name.substr(end)) != suffixes.end();
}

std::vector<std::filesystem::path> textureFiles(const SceneDescription& scene) {
    std::vector<std::filesystem::path> files;
    for (const auto& [name, texture] : scene.textures)
        if (texture.kind == TextureDesc::Kind::File)
            files.push_back(texture.resolvedPath);
    return files;
}

void requireFramesWritable(const std::string& outDir, const FrameFiles& frames,
                           const std::filesystem::path& stats,
                           const std::vector<std::filesystem::path>& inputs) {
    namespace fs = std::filesystem;
    if (outDir.empty())
        return;
    std::error_code ec;
    if (!stats.empty() &&
        fs::equivalent(stats.has_parent_path() ? stats.parent_path() : fs::path("."), outDir, ec) &&
        frames.contains(stats.filename().string()))
        throw UsageError{"--stats: '" + stats.string() + "' is one of the frames that --out-dir '" +
                         outDir + "' receives; writing both there would replace the frame"};
    // Only what is there already can be in the way: one pass over the folder.
    for (fs::directory_iterator it(outDir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (!frames.contains(name))
            continue;
        const fs::file_status status = fs::status(it->path(), ec);  // links followed
        if (!ec && fs::is_regular_file(status))
            requireNotAnInput("--out-dir", it->path(), inputs);
        if (ec || fs::is_regular_file(status))
            continue;
        throw UsageError{"--out-dir: '" + it->path().string() + "' is " +
                         (fs::is_directory(status)
                              ? "a folder"
                              : "not a regular file (a device, pipe or socket is never replaced)") +
                         ", and a frame of this run goes there"};
    }
}

namespace {

/// Why `text` is not an image size "WxH" (empty when it is one, stored in `size`).
std::string sizeProblem(const std::string& text, std::pair<int, int>* size) {
    const auto x = text.find('x');
    if (x == std::string::npos)
        return "expected WxH (e.g. 1200x900), got '" + text + "'";
    auto number = [](std::string_view s, int* v) {
        auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
        return ec == std::errc() && end == s.data() + s.size() && *v > 0 && *v <= kMaxImageSize;
    };
    if (!number(std::string_view(text).substr(0, x), &size->first) ||
        !number(std::string_view(text).substr(x + 1), &size->second))
        return "expected WxH with 1 <= W, H <= " + std::to_string(kMaxImageSize) +
               " (e.g. 1200x900), got '" + text + "'";
    return {};
}

}  // namespace

std::pair<int, int> parseSize(const std::string& text) {
    std::pair<int, int> size;
    const std::string problem = sizeProblem(text, &size);
    if (!problem.empty())
        throw UsageError{"--size: " + problem};
    return size;
}

CLI::Validator imageSize() {
    return CLI::Validator(
        [](std::string& text) {
            std::pair<int, int> size;
            return sizeProblem(text, &size);
        },
        "WxH");
}

void requireWritableFolder(const std::string& flag, const std::filesystem::path& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(dir, ec))
        throw UsageError{flag + ": folder '" + dir.string() + "' does not exist"};
    if (!fs::is_directory(dir, ec))
        throw UsageError{flag + ": '" + dir.string() + "' is not a folder"};
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw UsageError{flag + ": folder '" + dir.string() + "' is not writable"};
}

void requireWritableFile(const std::string& flag, const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw UsageError{flag + ": '" + path.string() + "' is a folder, not a file"};
    fs::path file;  // what the write replaces: a link is written through (writeFileAtomic)
    try {
        file = resolveLinks(path);
    } catch (const Error& e) {
        throw UsageError{flag + ": " + e.what()};
    }
    const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
    requireWritableFolder(flag, folder);
    // Found here rather than when the file is written, after the work.
    const std::string name = file.filename().string();
    const long nameMax = ::pathconf(folder.c_str(), _PC_NAME_MAX);
    if (nameMax > 0 && name.size() > std::size_t(nameMax))
        throw UsageError{flag + ": the file name '" + name.substr(0, 32) + "…' is " +
                         std::to_string(name.size()) + " bytes long; folder '" + folder.string() +
                         "' takes names of at most " + std::to_string(nameMax)};
    const long pathMax = ::pathconf(folder.c_str(), _PC_PATH_MAX);
    const std::string full = fs::absolute(file, ec).string();
    if (pathMax > 0 && full.size() >= std::size_t(pathMax))
        throw UsageError{flag + ": the path '" + file.string().substr(0, 32) + "…' is " +
                         std::to_string(full.size()) +
                         " bytes long, at least the system's limit of " + std::to_string(pathMax)};
    if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
        throw UsageError{flag + ": '" + path.string() +
                         "' is not a regular file (a device, pipe or socket is never replaced)"};
}

CameraDesc selectView(const SceneDescription& scene, const std::string& view) {
    if (view.empty())
        return scene.camera;
    if (const ViewDesc* v = scene.findView(view))
        return v->camera;
    std::string names;
    for (const ViewDesc& v : scene.views) names += (names.empty() ? "" : ", ") + v.name;
    throw UsageError{"--view: the scene has no view '" + view +
                     "' (views: " + (names.empty() ? std::string("none") : names) + ")"};
}

std::string enableFastPath(InterpRenderer& renderer) {
    std::string why;
    std::unique_ptr<IdRasterizer> r = createHeadlessIdRasterizer(&why);
    if (!r) {
        std::fprintf(stderr,
                     "irt: warning: no OpenGL context for the id buffer (%s); the fast path is "
                     "off, frames take the interpolate and slow paths only\n",
                     why.c_str());
        return "off";
    }
    std::string description = r->description();
    renderer.setIdRasterizer(std::move(r));
    return description;
}

std::string pathShares(const InterpFrame& frame, int width, int height) {
    const double n = double(width) * height;
    char buf[128];
    std::snprintf(buf, sizeof buf, ", %.1f%% fast, %.1f%% interpolated, %.1f%% slow",
                  100.0 * frame.paths[size_t(PixelPath::Fast)] / n,
                  100.0 * frame.paths[size_t(PixelPath::Interpolate)] / n,
                  100.0 * frame.paths[size_t(PixelPath::Slow)] / n);
    std::string out = buf;
    if (frame.reusedPixels) {
        std::snprintf(buf, sizeof buf, " (%.1f%% reused", 100.0 * frame.reusedPixels / n);
        out += buf;
        if (frame.relitPixels) {
            std::snprintf(buf, sizeof buf, ", %.1f%% relit", 100.0 * frame.relitPixels / n);
            out += buf;
        }
        out += ")";
    }
    return out;
}

FrameSequence::FrameSequence(const char* command, int frames, bool verify)
    : command_(command), asked_(frames), verify_(verify) {}

SequenceFrame FrameSequence::render(int index, const Scene& scene, const Camera& camera,
                                    const RenderOptions& options, InterpRenderer* renderer,
                                    double epsilon, bool withBase, const CancelToken* stop) {
    SequenceFrame out;
    if (!renderer) {
        out.base = renderBase(scene, camera, options, nullptr, stop);
        out.cancelled = out.base->cancelled;
        if (!out.cancelled)
            out.stats = frameStatsJson(index, *out.base);
        return out;
    }
    out.interp = renderer->render(camera, options, nullptr, stop);
    if ((out.cancelled = out.interp->frame.cancelled))
        return out;
    out.stats = interpFrameJson(index, *out.interp, *renderer, epsilon);
    out.line = pathShares(*out.interp, camera.width(), camera.height());
    if (verify_ || withBase) {
        out.base = renderBase(scene, camera, options, nullptr, stop);
        if ((out.cancelled = out.base->cancelled))
            return out;
    }
    if (verify_)
        out.line += verify(out.interp->frame, *out.base, epsilon, out.stats);
    return out;
}

nlohmann::json FrameSequence::interpFrameJson(int index, const InterpFrame& frame,
                                              const InterpRenderer& renderer, double epsilon) {
    nlohmann::json fj = frameStatsJson(index, frame.frame);
    addInterpStats(fj, frame, renderer.totals());
    fj["epsilon"] = epsilon;
    if (!frame.reprojection.failure.empty() && !warnedIdBuffer_) {
        std::fprintf(stderr, "irt: warning: the id buffer failed (%s); the fast path is off\n",
                     frame.reprojection.failure.c_str());
        warnedIdBuffer_ = true;
    }
    return fj;
}

std::string FrameSequence::verify(const FrameResult& frame, const FrameResult& base, double epsilon,
                                  nlohmann::json& fj) {
    const VerifyResult v = verifyFrame(frame.image, base.image, epsilon);
    fj["verify"] = verifyJson(v, base.wallMs);
    fj["verify"]["speedup"] = frame.wallMs > 0.0 ? base.wallMs / frame.wallMs : 0.0;
    totals_.violations += v.violations;
    totals_.violatingPixels += v.violatingPixels;
    totals_.maxRatio = std::max(totals_.maxRatio, v.maxRatio);
    baseMs_ += base.wallMs;
    char line[96];
    std::snprintf(line, sizeof line, "; base %.1f ms (%.2fx); %llu violations", base.wallMs,
                  base.wallMs / frame.wallMs, (unsigned long long)v.violations);
    return line;
}

void FrameSequence::add(nlohmann::json fj, double wallMs) {
    frames_.push_back(std::move(fj));
    wallMs_ += wallMs;
}

void FrameSequence::writeStats(const std::string& path, nlohmann::json stats,
                               const InterpRenderer* renderer, double epsilon,
                               const nlohmann::json& extra) const {
    nlohmann::json summary = summaryJson(frames_);
    summary.update(extra);
    if (verify_)
        summary.update(verifyTotalsJson(totals_, baseMs_));
    stats["frames"] = frames_;
    stats["summary"] = std::move(summary);
    if (renderer) {
        stats["epsilon"] = epsilon;
        stats["min_pixels"] = renderer->options().minPixels;
    }
    if (interrupted())
        stats["interrupted"] = {{"frames_done", done()}, {"frames_asked", asked_}};
    writeFileAtomic(path, stats.dump(2) + "\n");
}

int FrameSequence::finish() const {
    if (interrupted())
        std::fprintf(stderr, "%s: interrupted after %d of %d frames (%.1f ms)\n", command_, done(),
                     asked_, wallMs_);
    int status = kOk;
    if (verify_ && done() > 0) {
        std::fprintf(stderr,
                     "verify: %llu violations (%llu pixels) over %d frames, max ratio %.4f; base "
                     "%.1f ms in all (%.2fx)\n",
                     (unsigned long long)totals_.violations,
                     (unsigned long long)totals_.violatingPixels, done(), totals_.maxRatio, baseMs_,
                     baseMs_ / wallMs_);
        status = totals_.violations > 0 ? kViolations : kOk;
    }
    // Pixels over the bound are a bug, and say so even in an interrupted run.
    return interrupted() && status != kViolations ? interruptedStatus() : status;
}

TerminalProgress::TerminalProgress(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

TerminalProgress::~TerminalProgress() {
    if (!quiet_ && tty_ && lastShown_ >= 0)
        std::fputc('\n', stderr);
}

void TerminalProgress::onProgress(double fraction) {
    if (quiet_)
        return;
    const int percent = static_cast<int>(fraction * 100.0);
    if (tty_) {
        if (percent == lastShown_)
            return;
        constexpr int kBar = 30;
        const int filled = percent * kBar / 100;
        std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), filled,
                     "##############################", kBar - filled, "", percent);
    } else {
        if (percent / 25 == lastShown_ / 25 && lastShown_ >= 0)
            return;
        std::fprintf(stderr, "%s %d%%\n", label_.c_str(), percent / 25 * 25);
    }
    std::fflush(stderr);
    lastShown_ = percent;
}

}  // namespace irt::cli
