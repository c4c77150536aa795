#pragma once
// The pictures: Python with matplotlib in tools/, reading only a run's or a sweep's files.

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace jetpick::driver {

/// Runs tools/`script` with `args` when python3 has matplotlib, and says what happened; returns
/// false only when the script failed.
inline bool drawPictures(const std::string& script, const std::vector<std::string>& args) {
    if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
        std::cout << "no pictures: python3 with matplotlib is not installed (tools/setup.sh installs it)\n";
        return true;
    }
    std::string command = "/usr/bin/python3 '" + std::string(JETPICK_TOOLS_DIR) + "/" + script + "'";
    for (const std::string& a : args) command += " '" + a + "'";
    if (std::system(command.c_str()) != 0) {
        std::cerr << "jetpick: " << script << " failed; the data files are written\n";
        return false;
    }
    return true;
}

} // namespace jetpick::driver
