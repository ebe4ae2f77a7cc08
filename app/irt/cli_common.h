// SPDX-License-Identifier: MIT
//
// What the `irt` subcommands share: exit codes, signal handling, where they may write,
// argument parsing helpers, the terminal progress display, the interp fast path's set-up
// and what a sequence of frames (walk and replay) adds up.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <oneapi/tbb/global_control.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "interp/interp_renderer.h"
#include "interp/verify.h"
#include "render/renderer.h"
#include "scene/description.h"

namespace irt::cli {

/// Exit statuses: 0 success, 1 a failure while working (e.g. a file that cannot be
/// written), 2 bad input (flags, scene file), 3 pixels over the bound (--verify); a command
/// stopped by a signal returns interruptedStatus().
enum Exit { kOk = 0, kFailure = 1, kBadInput = 2, kViolations = 3 };

/// Makes the first SIGINT or SIGTERM cancel interruptToken() instead of killing the
/// process: the frame being rendered stops, and the command keeps what it finished (a walk
/// writes its finished frames and their stats) and exits with interruptedStatus(). A
/// second signal of either kind kills the process at once. A signal the process started
/// with ignored (nohup) stays ignored.
void stopOnInterrupt();
/// Cancelled by the first SIGINT or SIGTERM once stopOnInterrupt() has run.
const CancelToken& interruptToken();
/// 128 + the signal that cancelled interruptToken(), as a shell reports a process the
/// signal ended: 130 for Ctrl+C, 143 for SIGTERM.
int interruptedStatus();

/// Thrown for a bad flag value; printed as "irt: MESSAGE" with exit status 2.
struct UsageError {
    std::string message;
};

/// A real flag's check: a decimal number (CLI::Range lets NaN through, as it compares false
/// with both bounds) in [lo, hi]. It rewrites the text as the number it read, so register it
/// with Option::transform, not check (which hands CLI11 the text as typed: 010 would be 8).
CLI::Validator realRange(double lo, double hi);
/// A whole-number flag's check: a decimal number in [lo, hi]; register it with transform too.
CLI::Validator wholeRange(long lo, long hi);

/// A text flag's check: not empty (`--out ''` would otherwise mean "not given").
CLI::Validator nonEmpty();

/// An output path's check: not empty, and not a flag (`--stats -q` would otherwise write a
/// file named "-q" and leave the run unquiet). A file whose name starts with '-' is written
/// as ./-q.
CLI::Validator outputPath();

/// Throw UsageError unless output `out` is none of `inputs` (a --stats naming the scene
/// file would overwrite the scene).
void requireNotAnInput(const std::string& flag, const std::filesystem::path& out,
                       const std::vector<std::filesystem::path>& inputs);
/// Throw UsageError if two outputs name the same file.
void requireDistinct(const std::string& flagA, const std::filesystem::path& a,
                     const std::string& flagB, const std::filesystem::path& b);

/// The files a walk or replay writes into --out-dir: `prefix` + the frame number,
/// zero-padded to `digits` (as "%0*d" prints it), in [first, last], + one of `suffixes`
/// (".png", ".paths.png", …).
struct FrameFiles {
    std::string prefix;
    int digits = 0, first = 0, last = 0;
    std::vector<std::string> suffixes;

    /// Frame `k`'s name without a suffix: `prefix` + `k` zero-padded to `digits`.
    std::string name(int k) const;
    bool contains(const std::string& fileName) const;
};

/// Throw UsageError, before anything renders, if a frame cannot be written into `outDir`
/// (one of them is a folder, device, pipe or socket there, or one of `inputs`: the scene,
/// the edit script, a texture), or if `stats` is one of them.
void requireFramesWritable(const std::string& outDir, const FrameFiles& frames,
                           const std::filesystem::path& stats,
                           const std::vector<std::filesystem::path>& inputs);
/// The image files the scene's textures read: inputs that no output may replace.
std::vector<std::filesystem::path> textureFiles(const SceneDescription& scene);

/// The most --threads a command takes: oneTBB runs at most max(4 × cores, 256) threads
/// whatever it is told, so up to 256 are honoured on every machine.
constexpr int kMaxThreads = 256;

/// Lets a --threads value above the machine's cores run that many workers: oneTBB caps
/// every arena at the cores unless told otherwise, and warns on stderr. Keep the result
/// alive while rendering; null when `threads` is 0 (every core) or within the cores.
std::unique_ptr<tbb::global_control> allowThreads(int threads);

/// A real as printf's %g writes it (48, 12.5, 1e+09).
std::string formatReal(double v);

/// Parses "WxH" (e.g. "1200x900"); throws UsageError.
std::pair<int, int> parseSize(const std::string& text);
/// The --size flag's check: parseSize's, at parse time (so its error comes with the usage
/// hint, as the other flags' do).
CLI::Validator imageSize();

/// Where a command will write, checked before it does any work, so that a long render or
/// walk does not end in an error: throw UsageError (exit status 2) naming `flag` unless
/// `dir` is an existing folder this user may write into. A write that still fails later
/// (a full disk) reports itself, with exit status 1.
void requireWritableFolder(const std::string& flag, const std::filesystem::path& dir);
/// The same for a file: `path` is absent or a regular file (links followed), and its
/// folder (the current one if it names none) passes requireWritableFolder.
void requireWritableFile(const std::string& flag, const std::filesystem::path& path);

/// The camera of `view` ("" = the scene's default camera); throws UsageError naming the
/// views that exist.
CameraDesc selectView(const SceneDescription& scene, const std::string& view);

/// Gives `renderer` the fast path (SPEC 5) through a headless GL id rasterizer and returns
/// the rasterizer's description; where no GL context can be made, prints one warning and
/// returns "off".
std::string enableFastPath(InterpRenderer& renderer);

/// ", F% fast, I% interpolated, S% slow" of an interp frame of width × height pixels.
std::string pathShares(const InterpFrame& frame, int width, int height);

/// A frame of a walk or replay, as FrameSequence::render leaves it.
struct SequenceFrame {
    std::optional<InterpFrame> interp;  ///< interp mode: the frame, its paths and id buffer
    /// Base mode: the frame. Interp mode: the base tracer's frame of the same camera, when
    /// the run is verified or the caller asked for it; none otherwise.
    std::optional<FrameResult> base;
    nlohmann::json stats;  ///< the frame's entry in the stats file
    std::string line;      ///< what the frame's progress line adds: paths, verification
    bool cancelled = false;

    /// The frame of the run's mode: the one written, timed and shown.
    const FrameResult& result() const { return interp ? interp->frame : *base; }
};

/// What walk and replay keep over a sequence of frames: each finished frame's statistics,
/// the verify tallies and the id buffer's one warning. It writes the stats file and gives
/// the run's exit status.
class FrameSequence {
public:
    /// `command` names the run in its closing lines; `frames` is how many were asked for.
    FrameSequence(const char* command, int frames, bool verify);

    /// Renders frame `index` of `camera`: through `renderer` (its scene is `scene`) when
    /// given, else by the base tracer. In interp mode the base tracer renders the frame
    /// too when the run is verified or `withBase`, and the frame is checked against it.
    SequenceFrame render(int index, const Scene& scene, const Camera& camera,
                         const RenderOptions& options, InterpRenderer* renderer, double epsilon,
                         bool withBase, const CancelToken* stop);
    /// A finished frame.
    void add(nlohmann::json fj, double wallMs);

    int done() const { return int(frames_.size()); }
    bool interrupted() const { return done() < asked_; }
    double wallMs() const { return wallMs_; }

    /// Writes `stats`, the command's own keys, atomically to `path`, with "frames",
    /// "summary" (summaryJson's, `extra`'s and, when verified, the tallies), interp's
    /// "epsilon" and "min_pixels" when `renderer` is given, and "interrupted" if so.
    void writeStats(const std::string& path, nlohmann::json stats, const InterpRenderer* renderer,
                    double epsilon, const nlohmann::json& extra = nlohmann::json::object()) const;
    /// The end of the run: a "COMMAND: interrupted after D of N frames" line if a signal
    /// stopped it (the caller prints its own summary otherwise), the verify line of the
    /// finished frames when verified, and the exit status: kViolations if they had any, else
    /// interruptedStatus() if interrupted, else kOk.
    int finish() const;

private:
    /// The statistics of interp frame `index`: its own, the cache's and epsilon. Prints one
    /// warning, the first time a frame's id buffer failed (its fast path is off).
    nlohmann::json interpFrameJson(int index, const InterpFrame& frame,
                                   const InterpRenderer& renderer, double epsilon);
    /// Checks `frame` against `base`: sets fj["verify"], adds to the tallies and returns
    /// "; base B ms (Sx); N violations" for the frame's line.
    std::string verify(const FrameResult& frame, const FrameResult& base, double epsilon,
                       nlohmann::json& fj);

    const char* command_;
    int asked_;
    bool verify_;
    nlohmann::json frames_ = nlohmann::json::array();
    double wallMs_ = 0.0;
    VerifyResult totals_;  ///< over the verified frames (its psnr unused)
    double baseMs_ = 0.0;
    bool warnedIdBuffer_ = false;
};

/// Prints a progress bar to stderr: redrawn in place on a terminal, a line per quarter
/// otherwise, nothing when quiet.
class TerminalProgress : public RenderObserver {
public:
    TerminalProgress(std::string label, bool quiet);
    ~TerminalProgress() override;
    void onProgress(double fraction) override;

private:
    std::string label_;
    bool quiet_;
    bool tty_;
    int lastShown_ = -1;
};

}  // namespace irt::cli
