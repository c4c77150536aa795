// jetpick spectrum: the Welch spectrum of any force history (analysis/Spectrum.h).
#include "Commands.h"
#include "Output.h"
#include "SceneFile.h"
#include "SummaryFile.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;

namespace jetpick::driver {

void readForceCsv(const std::string& path, std::vector<double>& travel,
                  std::array<std::vector<double>, 3>& force) {
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "", "cannot open the force history");
    std::string line;
    if (!std::getline(in, line)) throw InputError(path, 1, "", "empty file");
    rejectNonAscii(line, path);
    std::vector<std::string> header;
    {
        std::stringstream ss(line);
        std::string name;
        while (std::getline(ss, name, ',')) header.push_back(name);
    }
    const char* wanted[4] = {"travel_mm", "Fc_N", "Fn_N", "Fs_N"};
    size_t column[4];
    for (int c = 0; c < 4; ++c) {
        const auto it = std::find(header.begin(), header.end(), wanted[c]);
        if (it == header.end()) throw InputError(path, 1, wanted[c], "missing column");
        column[c] = size_t(it - header.begin());
    }
    int lineNo = 1;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.empty()) continue;
        rejectNonAscii(line, path);
        std::vector<std::string> fields;
        std::stringstream ss(line);
        std::string f;
        while (std::getline(ss, f, ',')) fields.push_back(f);
        double v[4];
        for (int c = 0; c < 4; ++c) {
            if (column[c] >= fields.size()) throw InputError(path, lineNo, wanted[c], "missing value");
            char* end = nullptr;
            v[c] = std::strtod(fields[column[c]].c_str(), &end);
            if (end == fields[column[c]].c_str() || *end != '\0' || !std::isfinite(v[c]))
                throw InputError(path, lineNo, wanted[c], "'" + fields[column[c]] + "' is not a number");
        }
        if (!travel.empty() && v[0] * 1e-3 <= travel.back())
            throw InputError(path, lineNo, "travel_mm", "travel must increase from row to row");
        travel.push_back(v[0] * 1e-3);
        for (int c = 0; c < 3; ++c) force[size_t(c)].push_back(v[c + 1]);
    }
}

int spectrumCommand(const SpectrumOptions& opt) {
    std::vector<double> travel;
    std::array<std::vector<double>, 3> force;
    try {
        readForceCsv(opt.file, travel, force);
    } catch (const InputError& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kBadInput;
    }
    if (travel.size() < 16) {
        std::cerr << "jetpick: " << opt.file << ": " << travel.size() << " samples, at least 16 needed\n";
        return kBadInput;
    }
    const double from = std::isnan(opt.from) ? travel.front() : opt.from * 1e-3;
    const double to = std::isnan(opt.to) ? travel.back() : opt.to * 1e-3;
    if (!(opt.overlap >= 0 && opt.overlap < 1) || !(opt.speed > 0) || opt.segment < 0 || opt.depth < 0) {
        std::cerr << "jetpick: spectrum: need 0 <= --overlap < 1, --speed-m-per-min > 0, --segment-mm and "
                     "--depth-mm >= 0\n";
        return kBadInput;
    }
    const double speed = opt.speed / 60.0; // m/s
    ForceSpectrum sp;
    try {
        WelchSettings ws;
        ws.overlap = opt.overlap;
        if (opt.segment > 0) {
            // The uniform spacing the samples get, then the segment in samples.
            const auto n = size_t(
                std::count_if(travel.begin(), travel.end(), [&](double x) { return x >= from && x <= to; }));
            ws.samples = std::min<size_t>(n, size_t(1) << 15);
            const double spacing = (to - from) / double(std::max<size_t>(ws.samples, 2) - 1);
            ws.segment = size_t(std::lround(opt.segment * 1e-3 / spacing));
        }
        sp = welchSpectrum(travel, {&force[0], &force[1], &force[2]}, from, to, ws);
    } catch (const std::invalid_argument& e) {
        std::cerr << "jetpick: " << opt.file << ": " << e.what() << "\n";
        return kBadInput;
    }
    const std::string out = opt.out.empty() ? fs::path(opt.file).parent_path().string() : opt.out;
    try {
        if (!out.empty()) makeDirectory(out);
        const std::string dir = out.empty() ? "" : out + "/";
        writeTextAtomic(dir + "spectrum.csv", spectrumCsv(sp, speed));
        writeTextAtomic(dir + "spectrum.json",
                        spectrumJson(sp, speed, opt.depth * 1e-3, from, to).dump(2) + "\n");
        std::cout << fmt::format(
            "{}: dominant {:.4g} per mm ({:.3g} Hz at {} m/min), {} segments of {:.4g} mm -> "
            "{}spectrum.csv\n",
            opt.file, sp.dominant[0] * 1e-3, sp.dominant[0] * speed, opt.speed, sp.segments,
            double(sp.segment) * sp.spacing * 1e3, dir);
    } catch (const std::exception& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kIo;
    }
    return kOk;
}

} // namespace jetpick::driver
