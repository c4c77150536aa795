#include "analysis/Chips.h"

#include <algorithm>

namespace jetpick {

ChipStatistics chipStatistics(const std::vector<ChipRecord>& chips, double from, double to, double minVolume,
                              double mergeTravel, double removedVolume) {
    ChipStatistics s;
    double lastEvent = -1e300;
    for (const ChipRecord& c : chips) {
        if (c.travel < from || c.travel > to) continue;
        ++s.fragments;
        s.volume += c.volume;
        if (c.volume < minVolume) continue;
        ++s.count;
        s.chipVolume += c.volume;
        s.largestVolume = std::max(s.largestVolume, c.volume);
        if (c.travel - lastEvent >= mergeTravel) {
            s.eventTravel.push_back(c.travel);
            ++s.events;
        }
        lastEvent = c.travel;
    }
    s.meanVolume = s.count > 0 ? s.chipVolume / double(s.count) : 0.0;
    if (s.events >= 2) s.meanSpacing = (s.eventTravel.back() - s.eventTravel.front()) / double(s.events - 1);
    s.removedShare = removedVolume > 0 ? s.volume / removedVolume : 0.0;
    return s;
}

} // namespace jetpick
