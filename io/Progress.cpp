#include "Progress.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <unistd.h>

namespace jetpick {

std::string formatDuration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    const long t = std::lround(s);
    char buf[32];
    if (t >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

Progress::Progress(std::string label, bool quiet)
    : mLabel(std::move(label)), mQuiet(quiet), mTerminal(isatty(STDERR_FILENO) == 1),
      mStart(std::chrono::steady_clock::now()), mLastDraw(mStart) {}

void Progress::update(double fraction, const std::string& status) {
    if (mQuiet) return;
    const auto now = std::chrono::steady_clock::now();
    const double sinceDraw = std::chrono::duration<double>(now - mLastDraw).count();
    const double elapsed = std::chrono::duration<double>(now - mStart).count();
    if (mTerminal) {
        if (mDrawn && sinceDraw < 0.2) return;
    } else {
        // A line every 10 % or every 30 s, whichever comes first.
        if (mDrawn && fraction - mLastFraction < 0.1 && sinceDraw < 30.0) return;
    }
    mLastDraw = now;
    mLastFraction = fraction;
    mDrawn = true;
    const double eta = fraction > 1e-6 ? elapsed * (1.0 - fraction) / fraction : NAN;
    const int pct = static_cast<int>(std::floor(100.0 * fraction));
    if (mTerminal) {
        const int width = 30, filled = static_cast<int>(width * fraction);
        std::string bar(static_cast<size_t>(std::max(0, filled)), '#');
        bar.resize(width, '.');
        std::fprintf(stderr, "\r%s [%s] %3d%%  elapsed %s  ETA %s  %s\033[K", mLabel.c_str(), bar.c_str(),
                     pct, formatDuration(elapsed).c_str(), formatDuration(eta).c_str(), status.c_str());
    } else {
        std::fprintf(stderr, "%s: %3d%%  elapsed %s  ETA %s  %s\n", mLabel.c_str(), pct,
                     formatDuration(elapsed).c_str(), formatDuration(eta).c_str(), status.c_str());
    }
    std::fflush(stderr);
}

void Progress::finish(const std::string& message) {
    if (mQuiet) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - mStart).count();
    if (mTerminal && mDrawn) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s: %s (%s)\n", mLabel.c_str(), message.c_str(), formatDuration(elapsed).c_str());
    std::fflush(stderr);
}

} // namespace jetpick
