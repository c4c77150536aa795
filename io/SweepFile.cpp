#include "SweepFile.h"

#include "InputText.h"
#include "SceneFile.h"
#include "scene/ParamTable.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <toml++/toml.h>

namespace jetpick {
namespace {

int lineOf(const toml::node& node) {
    return static_cast<int>(node.source().begin.line);
}

std::string numberText(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

/// The `--set` value text of one TOML value; strings go bare (a choice), numbers in shortest form.
std::string valueText(const toml::node& n, const std::string& file, const std::string& key) {
    if (auto s = n.as_string()) return s->get();
    if (auto i = n.as_integer()) return std::to_string(i->get());
    if (auto f = n.as_floating_point()) return numberText(f->get());
    if (auto b = n.as_boolean()) return b->get() ? "true" : "false";
    throw InputError(file, lineOf(n), key, "expected a string, a number or a boolean");
}

/// Checks key=value against the parameter table on a scratch scene; rethrows with the file's place.
void checkAssignment(const std::string& key, const std::string& value, const std::string& file, int line) {
    SceneDesc scratch;
    try {
        applyOverride(scratch, key + "=" + value, 1);
    } catch (const InputError& e) {
        throw InputError(file, line, key, e.reason);
    }
}

/// The values of one [vary] entry: an array, or a table {from, to, step} (inclusive of `to` up to
/// a millionth of a step).
std::vector<std::string> axisValues(const std::string& key, const toml::node& node, const std::string& file) {
    const int line = lineOf(node);
    std::vector<std::string> values;
    if (auto a = node.as_array()) {
        for (const toml::node& v : *a) values.push_back(valueText(v, file, key));
    } else if (auto t = node.as_table()) {
        double range[3] = {0, 0, 0};
        const char* names[3] = {"from", "to", "step"};
        for (int i = 0; i < 3; ++i) {
            const toml::node* v = t->get(names[i]);
            if (!v || !(v->is_integer() || v->is_floating_point()))
                throw InputError(file, line, key, std::string("a range needs a number '") + names[i] + "'");
            range[i] = v->is_integer() ? double(v->as_integer()->get()) : v->as_floating_point()->get();
        }
        if (t->size() != 3) throw InputError(file, line, key, "a range has only from, to and step");
        if (!(range[2] > 0.0) || !(range[1] >= range[0]))
            throw InputError(file, line, key, "a range needs step > 0 and to >= from");
        const double count = std::floor((range[1] - range[0]) / range[2] + 1e-6) + 1.0;
        if (count > 10000) throw InputError(file, line, key, "a range of more than 10000 values");
        for (int k = 0; k < int(count); ++k) values.push_back(numberText(range[0] + k * range[2]));
    } else {
        throw InputError(file, line, key, "expected a list of values or a range {from, to, step}");
    }
    if (values.empty()) throw InputError(file, line, key, "no values");
    for (const std::string& v : values) checkAssignment(key, v, file, line);
    return values;
}

} // namespace

SweepPlan parseSweepText(const std::string& text, const std::string& name, const std::string& dir) {
    const toml::table table = parseInputToml(text, name);
    SweepPlan plan;
    plan.path = name;
    for (const auto& [k, node] : table) {
        const std::string key(k.str());
        const int line = lineOf(node);
        if (key == "scene") {
            auto s = node.as_string();
            if (!s) throw InputError(name, line, key, "expected the path of a scene file");
            const std::filesystem::path p(s->get());
            plan.baseScene =
                p.is_absolute() || dir.empty() ? p.string() : (std::filesystem::path(dir) / p).string();
        } else if (key == "repeats") {
            auto n = node.as_integer();
            if (!n || n->get() < 1 || n->get() > 9)
                throw InputError(name, line, key, "expected a whole number of runs per point, 1 to 9");
            plan.repeats = int(n->get());
        } else if (key == "combine") {
            auto s = node.as_string();
            if (!s || (s->get() != "product" && s->get() != "list"))
                throw InputError(name, line, key, "expected \"product\" or \"list\"");
            plan.product = s->get() == "product";
        } else if (key == "set") {
            auto t = node.as_table();
            if (!t) throw InputError(name, line, key, "expected a table of scene keys");
            for (const auto& [sk, sv] : *t) {
                const std::string sceneKey(sk.str());
                if (!findParam(sceneKey))
                    throw InputError(name, lineOf(sv), sceneKey,
                                     "unknown scene key; run 'jetpick scene --print-defaults' for the keys");
                const std::string v = valueText(sv, name, sceneKey);
                checkAssignment(sceneKey, v, name, lineOf(sv));
                plan.fixed.push_back(sceneKey + "=" + v);
            }
        } else if (key == "vary") {
            std::vector<const toml::table*> groups;
            if (auto t = node.as_table()) {
                groups.push_back(t);
            } else if (auto a = node.as_array(); a && a->is_array_of_tables()) {
                for (const toml::node& g : *a) groups.push_back(g.as_table());
            } else {
                throw InputError(name, line, key, "expected [vary] or [[vary]] tables of scene keys");
            }
            for (const toml::table* t : groups) {
                std::vector<SweepAxis> axes;
                for (const auto& [sk, sv] : *t) {
                    const std::string sceneKey(sk.str());
                    if (!findParam(sceneKey))
                        throw InputError(
                            name, lineOf(sv), sceneKey,
                            "unknown scene key; run 'jetpick scene --print-defaults' for the keys");
                    axes.push_back({sceneKey, axisValues(sceneKey, sv, name), lineOf(sv)});
                }
                // toml++ keeps a table's keys sorted: put the axes back in the file's order.
                std::stable_sort(axes.begin(), axes.end(),
                                 [](const SweepAxis& x, const SweepAxis& y) { return x.line < y.line; });
                if (axes.empty()) throw InputError(name, lineOf(*t), "vary", "a [vary] table with no keys");
                plan.groups.push_back(std::move(axes));
            }
        } else {
            throw InputError(name, line, key,
                             "unknown key of a sweep file (scene, combine, repeats, [set], [vary])");
        }
    }
    if (plan.groups.empty()) throw InputError(name, 0, "vary", "a sweep needs at least one key in [vary]");
    if (plan.repeats > 1) {
        // Each depth N times, in place: the repeats of a point follow each other.
        const std::vector<double> factors = repeatFactors(plan.repeats);
        for (std::vector<SweepAxis>& axes : plan.groups) {
            auto depth = std::find_if(axes.begin(), axes.end(),
                                      [](const SweepAxis& a) { return a.key == "pick.depth_mm"; });
            if (depth == axes.end())
                throw InputError(
                    name, axes.front().line, "repeats",
                    "repeats needs \"pick.depth_mm\" in every [vary] group (the repeats are depths)");
            std::vector<std::string> values;
            for (const std::string& v : depth->values)
                for (const double f : factors) {
                    // In the scene file's precision (nine decimals of a millimetre), as it would be written.
                    char rounded[64];
                    std::snprintf(rounded, sizeof rounded, "%.9f", std::strtod(v.c_str(), nullptr) * f);
                    values.push_back(numberText(std::strtod(rounded, nullptr)));
                }
            depth->values = std::move(values);
        }
    }
    double runs = 0;
    for (const std::vector<SweepAxis>& axes : plan.groups) {
        double n = plan.product ? 1.0 : double(axes.front().values.size());
        for (const SweepAxis& a : axes) {
            if (plan.product) n *= double(a.values.size());
            if (!plan.product && a.values.size() != axes.front().values.size())
                throw InputError(name, a.line, a.key,
                                 "combine = \"list\" needs the same number of values for every key (" +
                                     axes.front().key + " has " + std::to_string(axes.front().values.size()) +
                                     ", this one " + std::to_string(a.values.size()) + ")");
            if (std::find(plan.keys.begin(), plan.keys.end(), a.key) == plan.keys.end())
                plan.keys.push_back(a.key);
        }
        runs += n;
    }
    if (runs > 100000) throw InputError(name, 0, "vary", "more than 100000 runs");
    return plan;
}

SweepPlan readSweepFile(const std::string& path) {
    return parseSweepText(readInputFile(path, "sweep file"), path,
                          std::filesystem::path(path).parent_path().string());
}

std::vector<double> repeatFactors(int repeats) {
    std::vector<double> f;
    for (int k = 0; k < repeats; ++k) f.push_back(1.0 + 0.005 * (k - 0.5 * (repeats - 1)));
    return f;
}

std::vector<SweepPoint> sweepPoints(const SweepPlan& plan) {
    std::vector<SweepPoint> points;
    for (const std::vector<SweepAxis>& axes : plan.groups) {
        const size_t na = axes.size();
        size_t total = plan.product ? 1 : axes.front().values.size();
        if (plan.product)
            for (const SweepAxis& a : axes) total *= a.values.size();
        for (size_t r = 0; r < total; ++r) {
            SweepPoint p;
            p.overrides = plan.fixed;
            p.values.assign(plan.keys.size(), "");
            std::vector<size_t> pick(na);
            // Mixed radix, the last axis fastest.
            size_t rest = r;
            for (size_t a = na; a-- > 0;) {
                const size_t n = axes[a].values.size();
                pick[a] = plan.product ? rest % n : r;
                if (plan.product) rest /= n;
            }
            for (size_t a = 0; a < na; ++a) {
                const std::string& v = axes[a].values[pick[a]];
                const size_t column =
                    size_t(std::find(plan.keys.begin(), plan.keys.end(), axes[a].key) - plan.keys.begin());
                p.values[column] = v;
                p.overrides.push_back(axes[a].key + "=" + v);
            }
            points.push_back(std::move(p));
        }
    }
    return points;
}

} // namespace jetpick
