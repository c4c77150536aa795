#include "SceneFile.h"

#include "InputText.h"
#include "scene/Fidelity.h"
#include "scene/ParamTable.h"
#include "scene/SceneError.h"
#include "sim/SceneCheck.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <toml++/toml.h>

namespace jetpick {
namespace {

std::string describe(const std::string& file, int line, const std::string& key, const std::string& message) {
    std::ostringstream os;
    os << file;
    if (line > 0) os << ":" << line;
    os << ": ";
    if (!key.empty()) os << "key '" << key << "': ";
    os << message;
    return os.str();
}

int lineOf(const toml::node& node) {
    return static_cast<int>(node.source().begin.line);
}

std::string typeName(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a number";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::table:
        return "a table";
    case toml::node_type::array:
        return "an array";
    default:
        return "a date or time";
    }
}

/// Sets one parameter from a TOML value; `file`/`line` for messages.
void assign(SceneDesc& scene, const ParamSpec& p, const toml::node& value, const std::string& file,
            int line) {
    switch (p.kind) {
    case ParamKind::Real: {
        double v;
        if (auto i = value.as_integer())
            v = double(i->get());
        else if (auto f = value.as_floating_point())
            v = f->get();
        else
            throw InputError(file, line, p.key,
                             "expected a number (" + std::string(p.unit) + "), got " + typeName(value));
        if (auto why = p.checkReal(v); !why.empty()) throw InputError(file, line, p.key, why);
        *p.real(scene) = v * p.toSI;
        return;
    }
    case ParamKind::Integer: {
        auto i = value.as_integer();
        if (!i) throw InputError(file, line, p.key, "expected an integer, got " + typeName(value));
        if (auto why = p.checkReal(double(i->get())); !why.empty()) throw InputError(file, line, p.key, why);
        *p.integer(scene) = static_cast<int>(i->get());
        return;
    }
    case ParamKind::Boolean: {
        auto b = value.as_boolean();
        if (!b) throw InputError(file, line, p.key, "expected true or false, got " + typeName(value));
        *p.boolean(scene) = b->get();
        return;
    }
    case ParamKind::Choice: {
        auto s = value.as_string();
        if (!s)
            throw InputError(file, line, p.key,
                             "expected a string, " + p.rangeText() + ", got " + typeName(value));
        if (auto why = p.checkChoice(s->get()); !why.empty()) throw InputError(file, line, p.key, why);
        *p.choice(scene) = s->get();
        return;
    }
    }
}

using KeyLines = std::map<std::string, int>;

void readTable(SceneDesc& scene, const toml::table& table, const std::string& prefix, const std::string& file,
               KeyLines& lines) {
    for (const auto& [k, node] : table) {
        const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        const int line = lineOf(node);
        if (const ParamSpec* p = findParam(key)) {
            assign(scene, *p, node, file, line);
            lines[key] = line;
            continue;
        }
        if (auto sub = node.as_table(); sub && prefix.empty()) {
            bool known = false;
            for (const ParamSpec& p : paramTable())
                if (std::string(p.key).rfind(key + ".", 0) == 0) known = true;
            if (!known)
                throw InputError(file, line, key, "unknown section; run 'jetpick scene --print-defaults'");
            readTable(scene, *sub, key, file, lines);
            continue;
        }
        throw InputError(file, line, key, "unknown key; run 'jetpick scene --print-defaults' for the keys");
    }
}

int lineOfKey(const KeyLines& lines, const std::string& key) {
    auto it = lines.find(key);
    return it == lines.end() ? 0 : it->second;
}

void checkRelations(const SceneDesc& s, const std::string& origin, const KeyLines& lines) {
    try {
        checkScene(s);
    } catch (const SceneError& e) {
        throw InputError(origin, lineOfKey(lines, e.key), e.key, e.reason);
    }
}

} // namespace

InputError::InputError(std::string f, int l, std::string k, const std::string& message)
    : std::runtime_error(describe(f, l, k, message)), file(std::move(f)), line(l), key(std::move(k)),
      reason(message) {}

void rejectNonAscii(const std::string& text, const std::string& name) {
    int line = 1;
    for (size_t i = 0; i < text.size(); ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n') ++line;
        if (c >= 0x80 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t')) {
            std::ostringstream os;
            os << "byte 0x" << std::hex << int(c) << " at offset " << std::dec << i
               << " is not printable ASCII; scene and sweep files must be plain ASCII";
            throw InputError(name, line, "", os.str());
        }
    }
}

std::string readInputFile(const std::string& path, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "", "cannot open the " + what);
    std::ostringstream os;
    os << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "", "cannot read the " + what);
    return os.str();
}

toml::table parseInputToml(const std::string& text, const std::string& name) {
    rejectNonAscii(text, name);
    try {
        return toml::parse(text, name);
    } catch (const toml::parse_error& e) {
        throw InputError(name, static_cast<int>(e.source().begin.line), "",
                         "malformed TOML: " + std::string(e.description()));
    }
}

SceneDesc parseSceneText(const std::string& text, const std::string& name) {
    const toml::table table = parseInputToml(text, name);
    SceneDesc scene;
    KeyLines lines;
    readTable(scene, table, "", name, lines);
    checkRelations(scene, name, lines);
    return scene;
}

SceneDesc readSceneFile(const std::string& path) {
    return parseSceneText(readInputFile(path, "scene file"), path);
}

void applyOverride(SceneDesc& scene, const std::string& assignment, int index) {
    const std::string origin = "--set #" + std::to_string(index);
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError(origin, 0, "", "expected key=value, got '" + assignment + "'");
    std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
    rejectNonAscii(assignment, origin);
    const ParamSpec* p = findParam(key);
    if (!p)
        throw InputError(origin, 0, key, "unknown key; run 'jetpick scene --print-defaults' for the keys");
    // A choice may be given bare (jet.mode=JCP); everything else is a TOML value.
    if (p->kind == ParamKind::Choice && (value.empty() || value.front() != '"')) value = "\"" + value + "\"";
    toml::table t;
    try {
        t = toml::parse("v = " + value, origin);
    } catch (const toml::parse_error& e) {
        throw InputError(origin, 0, key,
                         "cannot read value '" + assignment.substr(eq + 1) +
                             "': " + std::string(e.description()));
    }
    assign(scene, *p, *t.get("v"), origin, 0);
}

SceneDesc resolveScene(const SceneDesc& base, const std::vector<std::string>& sets,
                       const std::string& fidelity) {
    SceneDesc scene = base;
    for (size_t i = 0; i < sets.size(); ++i) applyOverride(scene, sets[i], int(i) + 1);
    if (!fidelity.empty()) {
        applyFidelity(scene, fidelity);
        for (size_t i = 0; i < sets.size(); ++i) applyOverride(scene, sets[i], int(i) + 1);
    }
    return scene;
}

void validateScene(const SceneDesc& s, const std::string& origin) {
    checkRelations(s, origin, {});
}

std::string sceneToToml(const SceneDesc& scene, bool documented) {
    std::ostringstream os;
    std::string section;
    for (const ParamSpec& p : paramTable()) {
        const std::string key = p.key;
        const auto dot = key.find('.');
        const std::string sec = key.substr(0, dot), name = key.substr(dot + 1);
        if (sec != section) {
            os << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
            section = sec;
        }
        if (documented) {
            os << "# " << p.doc << "\n# unit: " << p.unit << ", allowed: " << p.rangeText() << "\n";
        }
        os << name << " = " << p.valueText(scene) << "\n";
    }
    return os.str();
}

} // namespace jetpick
