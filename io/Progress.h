#pragma once
// Progress on stderr: an in-place bar with ETA on a terminal, one line per interval otherwise,
// nothing when quiet.

#include <chrono>
#include <string>

namespace jetpick {

class Progress {
  public:
    Progress(std::string label, bool quiet);
    /// `fraction` in [0, 1]; `status` is a short text shown after the bar. Throttled: cheap to call
    /// every step.
    void update(double fraction, const std::string& status);
    /// Ends the bar with a final line.
    void finish(const std::string& message);

  private:
    std::string mLabel;
    bool mQuiet, mTerminal;
    std::chrono::steady_clock::time_point mStart, mLastDraw;
    double mLastFraction = -1.0;
    bool mDrawn = false;
};

/// Seconds as "1:05" or "1:02:03".
std::string formatDuration(double seconds);

} // namespace jetpick
