#include "StudyCommon.h"

#include "SceneFile.h"
#include "scene/Fidelity.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fcntl.h>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <omp.h>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace jetpick::driver {
namespace {

/// Starts `args` with its output in `log`; returns the child's pid, or -1.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    return rc == 0 ? pid : -1;
}

} // namespace

std::map<std::string, std::string> runChildren(const std::vector<ChildRun>& children, int jobs, bool quiet) {
    std::map<pid_t, std::pair<size_t, std::chrono::steady_clock::time_point>> running;
    std::map<std::string, std::string> failures;
    size_t next = 0, done = 0;
    while (next < children.size() || !running.empty()) {
        while (next < children.size() && running.size() < size_t(std::max(1, jobs))) {
            const size_t k = next++;
            const pid_t pid = spawn(children[k].args, children[k].log);
            if (pid < 0) {
                failures[children[k].name] = "failed to start";
                ++done;
                continue;
            }
            running[pid] = {k, std::chrono::steady_clock::now()};
        }
        if (running.empty()) continue;
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        auto it = running.find(pid);
        if (it == running.end()) continue;
        const ChildRun& c = children[it->second.first];
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
        running.erase(it);
        ++done;
        const int code =
            WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
        if (code != 0) failures[c.name] = fmt::format("failed (exit {}, see {})", code, c.logShown);
        if (!quiet)
            std::cout << fmt::format("[{}/{}] {} {} in {:.0f} s\n", done, children.size(), c.name,
                                     code == 0 ? "completed" : fmt::format("failed (exit {})", code), seconds)
                      << std::flush;
    }
    return failures;
}

std::vector<std::string> studyRunArguments(const std::string& exe, const StudyRun& r, const std::string& root,
                                           int threads) {
    const std::string at = root.empty() ? "" : root + "/";
    std::vector<std::string> a = {exe, "run", at + "scenes/" + r.name + ".toml"};
    if (!r.fidelity.empty()) a.insert(a.end(), {"--fidelity", r.fidelity});
    for (const std::string& s : r.sets) a.insert(a.end(), {"--set", s});
    a.insert(a.end(), {"--out", at + "runs/" + r.name, "--threads", std::to_string(threads), "--quiet"});
    return a;
}

std::vector<ChildRun> pendingRuns(const std::vector<const StudyRun*>& runs, const std::string& exe,
                                  const std::string& root, int threads, bool resume, bool quiet) {
    std::vector<ChildRun> children;
    for (const StudyRun* r : runs) {
        const std::string dir = root + "/runs/" + r->name;
        if (resume && runCompleted(dir)) {
            if (resolvedSceneIn(dir) == r->resolvedText) continue; // completed on this scene
            if (!quiet) std::cout << r->name << ": completed on another scene (changed since); run again\n";
        }
        children.push_back(
            {r->name, studyRunArguments(exe, *r, root, threads), dir + ".log", "runs/" + r->name + ".log"});
    }
    return children;
}

StudyProcesses studyProcesses(int threads, int jobs) {
    const int total = threads > 0 ? threads : omp_get_num_procs();
    return {selfExecutable(), std::max(1, total / jobs)};
}

double decreaseRatePct(double alone, double with) {
    if (!std::isfinite(alone) || !std::isfinite(with) || alone == 0.0) return std::nan("");
    return 100.0 * (alone - with) / alone;
}

bool reportFailures(const std::string& command, const std::map<std::string, std::string>& failures) {
    for (const auto& [name, why] : failures)
        std::cerr << "jetpick: " << command << ": " << name << " " << why << "\n";
    return !failures.empty();
}

std::string selfExecutable() {
    try {
        return std::filesystem::canonical("/proc/self/exe").string();
    } catch (const std::filesystem::filesystem_error&) {
        return "jetpick";
    }
}

json readSummary(const std::string& path) {
    std::ifstream in(path);
    if (!in) return json();
    try {
        return json::parse(in);
    } catch (const json::exception&) {
        return json();
    }
}

bool summaryCompleted(const json& summary) {
    return summary.is_object() && summary.value("status", "") == "completed";
}

bool runCompleted(const std::string& dir) {
    return summaryCompleted(readSummary(dir + "/summary.json"));
}

std::optional<std::string> resolvedSceneIn(const std::string& dir) {
    std::ifstream in(dir + "/scene.resolved.toml", std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in) return std::nullopt;
    return text.str();
}

bool completedOnScene(const std::string& dir, const std::string& resolvedText) {
    return runCompleted(dir) && resolvedSceneIn(dir) == resolvedText;
}

bool checkProcessCounts(const std::string& command, int jobs, int threads) {
    if (jobs < 1 || jobs > 256) {
        std::cerr << "jetpick: " << command << ": --jobs: " << jobs << " is not a process count (1..256)\n";
        return false;
    }
    if (threads < 0 || threads > 1024) {
        std::cerr << "jetpick: " << command << ": --threads: " << threads
                  << " is not a thread count (1..1024, 0 = all)\n";
        return false;
    }
    return true;
}

std::string jsonNumber(const json& j, const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "";
    return fmt::format("{}", j[key].get<double>());
}

const json& jsonBlock(const json& j, const char* key) {
    static const json empty = json::object();
    return j.is_object() && j.contains(key) && j[key].is_object() ? j[key] : empty;
}

std::string shellQuote(const std::string& s) {
    if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
                                          "._-/=+:,") == std::string::npos)
        return s;
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

} // namespace jetpick::driver
