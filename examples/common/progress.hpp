#pragma once
// Console progress and run control of the main job: a line per stage and a
// bar that redraws in place (plain lines when the output is not a terminal);
// its options and exit codes; child processes run from an argument vector;
// SIGINT/SIGTERM/SIGHUP handled on a thread of their own; and the report
// folder staged beside --out and moved into place only when it is complete.

#include <fcntl.h>  // AT_FDCWD
#include <signal.h>
#include <spawn.h>
#include <stdio.h>  // renameat2 (glibc >= 2.28)
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

extern char** environ;

namespace paper {

class stage_log {
public:
    explicit stage_log(int stages) : stages_(stages), start_(clock::now()) {}

    void begin(const std::string& what) {
        ++current_;
        stage_start_ = clock::now();
        std::printf("[%d/%d] %s\n", current_, stages_, what.c_str());
        std::fflush(stdout);
    }
    void done(const std::string& summary) const {
        std::printf("      %s (%.2f s)\n", summary.c_str(), seconds_since(stage_start_));
        std::fflush(stdout);
    }
    [[nodiscard]] double total_seconds() const { return seconds_since(start_); }

private:
    using clock = std::chrono::steady_clock;
    static double seconds_since(clock::time_point t) {
        return std::chrono::duration<double>(clock::now() - t).count();
    }
    int stages_;
    int current_ = 0;
    clock::time_point start_, stage_start_;
};

class progress_bar {
public:
    progress_bar(std::string label, long total)
        : label_(std::move(label)), total_(total > 0 ? total : 1), tty_(isatty(fileno(stdout)) != 0) {}
    ~progress_bar() { finish(); }

    void update(long done) {
        const int pct = static_cast<int>(100 * std::min(done, total_) / total_);
        if (pct == shown_) return;
        shown_ = pct;
        if (tty_) {
            const int width = 30, filled = pct * width / 100;
            std::printf("\r      %-22s [%s%s] %3d%%", label_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                        std::string(static_cast<std::size_t>(width - filled), '.').c_str(), pct);
            std::fflush(stdout);
        } else if (pct % 25 == 0) {
            std::printf("      %s: %d%%\n", label_.c_str(), pct);
        }
    }
    void finish() {
        if (finished_) return;
        finished_ = true;
        update(total_);
        if (tty_) std::printf("\n");
        std::fflush(stdout);
    }

private:
    std::string label_;
    long total_;
    bool tty_;
    int shown_ = -1;
    bool finished_ = false;
};

// ---------------------------------------------------------------- options and exit codes

// Exit codes: 0 the report is in place; 1 a stage failed; 2 the command line
// or the --out folder is unusable (also found half-way: a full disk); a
// plotting child's own exit code when it failed; and death by the signal
// that interrupted the run (a shell shows 130 for Ctrl-C).
inline constexpr int exit_failure = 1, exit_usage = 2;

// A bad option or an unusable --out: exit code 2, one line.
struct usage_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct run_options {
    std::string out = "report";
    double rate = 100e3;             // scenario B sample rate, Hz
    std::string reference = "both";  // pwm, duty or both
    bool quick = false;              // reduced sizes (the test of the main job)
};
inline constexpr double min_rate = 1e3, max_rate = 1e7;

// Every option checked before any work, whatever parsed it: a NaN compares
// false with both ends of a range, so finiteness is tested on its own.
inline void check_options(const run_options& o) {
    if (o.out.empty()) throw usage_error("--out: the folder name is empty");
    // "--out= --quick" hands "--quick" to --out; a folder really named so is written ./-name
    if (o.out.front() == '-')
        throw usage_error("--out: '" + o.out + "' looks like an option; write ./" + o.out + " for a folder of that name");
    if (!std::isfinite(o.rate) || o.rate < min_rate || o.rate > max_rate) {
        char b[160];
        std::snprintf(b, sizeof b, "--rate: %g Hz is not a sample rate in [%g, %g] Hz", o.rate, min_rate, max_rate);
        throw usage_error(b);
    }
    if (o.reference != "pwm" && o.reference != "duty" && o.reference != "both")
        throw usage_error("--reference: '" + o.reference + "' is not one of pwm, duty, both");
}

// A message on one line, whatever the exception held.
inline std::string one_line(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    std::replace(s.begin(), s.end(), '\r', ' ');
    return s;
}

// ---------------------------------------------------------------- interruption

// SIGINT, SIGTERM and SIGHUP are blocked in every thread and taken by a
// thread of its own (sigwait), where ordinary code may run: it forwards the
// signal to a running child, waits for the child to end, runs the cleanup
// (removing the staged report) and then ends the process by the same signal,
// so the caller sees an interrupted run, never a finished one.
class interruption {
public:
    // Call first thing in main, before any thread exists, so that every
    // thread inherits the blocked mask. The object lives to the end.
    static interruption& start() {
        static interruption* one = new interruption();  // never destroyed: the watcher may outlive main
        current_ptr() = one;
        return *one;
    }
    static interruption* current() { return current_ptr(); }

    static sigset_t signals() {
        sigset_t s;
        sigemptyset(&s);
        for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&s, sig);
        return s;
    }

    // The cleanup of an interrupted run; nullptr once nothing is to be undone.
    void on_signal(std::function<void()> cleanup) {
        std::lock_guard<std::mutex> lock(mutex_);
        cleanup_ = std::move(cleanup);
    }
    // While held, no cleanup runs and no signal ends the process (held
    // across the final move of the report into place).
    [[nodiscard]] std::unique_lock<std::mutex> hold() { return std::unique_lock<std::mutex>(mutex_); }
    // on_signal(nullptr) for a caller that holds hold() already.
    void clear_cleanup(const std::unique_lock<std::mutex>& held) {
        if (held.mutex() == &mutex_ && held.owns_lock()) cleanup_ = nullptr;
    }
    void set_child(pid_t pid) { child_.store(pid); }
    [[nodiscard]] int interrupted_by() const { return signal_.load(); }

    // For the main thread once the run has been interrupted: waits for the
    // watcher's cleanup and ends the process by the signal. note ends the
    // one line that says so (what became of the report).
    [[noreturn]] void end_interrupted(const char* note) {
        const int sig = signal_.load();
        std::lock_guard<std::mutex> lock(mutex_);
        announce(sig, note);
        die_by(sig);
    }

    // Ends the process by sig with its default action.
    [[noreturn]] static void die_by(int sig) {
        std::fflush(stdout);
        std::signal(sig, SIG_DFL);
        sigset_t s;
        sigemptyset(&s);
        sigaddset(&s, sig);
        pthread_sigmask(SIG_UNBLOCK, &s, nullptr);
        raise(sig);
        _exit(128 + sig);  // not reached for a terminating signal
    }

private:
    interruption() {
        const sigset_t s = signals();
        pthread_sigmask(SIG_BLOCK, &s, nullptr);
        std::thread([this] { watch(); }).detach();
    }
    static interruption*& current_ptr() {
        static interruption* p = nullptr;
        return p;
    }

    void watch() {
        const sigset_t s = signals();
        for (;;) {
            siginfo_t info{};
            const int sig = sigwaitinfo(&s, &info);
            if (sig <= 0) continue;
            signal_.store(sig);
            // A terminal's Ctrl-C reaches the child already (same process
            // group); a kill aimed at this process alone is passed on.
            const pid_t child = child_.load();
            if (child > 0) {
                if (info.si_code == SI_USER || info.si_code == SI_QUEUE) kill(child, sig);
                wait_for_exit(child, std::chrono::seconds(5));
            }
            std::lock_guard<std::mutex> lock(mutex_);
            const bool removed = static_cast<bool>(cleanup_);
            if (removed) {
                try {
                    cleanup_();
                } catch (...) {
                }
                cleanup_ = nullptr;
            }
            announce(sig, removed ? "; the unfinished report was removed" : "");
            die_by(sig);
        }
    }
    void announce(int sig, const char* note) {
        if (announced_.exchange(true)) return;
        std::fflush(stdout);
        std::fprintf(stderr, "\nsloop_paper_reproduction: interrupted (%s)%s\n", strsignal(sig), note);
    }
    // Polls without reaping, so the thread that started the child still
    // collects its status.
    static void wait_for_exit(pid_t pid, std::chrono::milliseconds limit) {
        const auto until = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < until) {
            siginfo_t info{};
            if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0) return;  // reaped
            if (info.si_pid == pid) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }

    std::mutex mutex_;
    std::function<void()> cleanup_;
    std::atomic<pid_t> child_{0};
    std::atomic<int> signal_{0};
    std::atomic<bool> announced_{false};
};

// ---------------------------------------------------------------- child processes

struct child_status {
    bool started = false;  // false: the program was not found or could not run
    int spawn_error = 0;   // errno of a failed start
    int exit_code = -1;    // when it exited
    int signal = 0;        // when a signal ended it

    [[nodiscard]] bool ok() const { return started && signal == 0 && exit_code == 0; }
    [[nodiscard]] std::string describe() const {
        if (!started) return std::string("could not start: ") + std::strerror(spawn_error);
        if (signal) return std::string("killed by signal ") + std::to_string(signal) + " (" + strsignal(signal) + ")";
        return "exited with status " + std::to_string(exit_code);
    }
};

// Runs argv[0] (looked up in PATH) with the arguments as they are: no shell
// parses them, so a folder name is data whatever characters it holds. The
// child starts with no signal blocked and the default action for the ones
// interruption takes, so Ctrl-C reaches it as it would any program.
inline child_status run_program(const std::vector<std::string>& args) {
    child_status st;
    if (args.empty()) return st;
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, defaults = interruption::signals();
    sigemptyset(&none);
    sigaddset(&defaults, SIGPIPE);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::fflush(stdout);  // the child's lines come after ours
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, argv[0], nullptr, &attr, argv.data(), environ);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) {
        st.spawn_error = rc;
        return st;
    }
    st.started = true;
    auto* watch = interruption::current();
    if (watch) watch->set_child(pid);
    int status = 0;
    pid_t w = 0;
    do {
        w = waitpid(pid, &status, 0);
    } while (w < 0 && errno == EINTR);
    if (watch) watch->set_child(0);
    if (w < 0) {
        st.exit_code = 127;
        return st;
    }
    if (WIFSIGNALED(status)) st.signal = WTERMSIG(status);
    else st.exit_code = WEXITSTATUS(status);
    return st;
}

// A child that failed ends the run: its signal or its exit code is the run's.
struct child_failure : std::runtime_error {
    child_status status;
    child_failure(const std::string& what, child_status s) : std::runtime_error(what), status(s) {}
};

// ---------------------------------------------------------------- the staged report folder

// The report is written into a temporary folder beside --out (same file
// system) and moved into place by commit() once complete, replacing an
// earlier report whole; an interrupted or failed run removes it. So --out
// only ever holds a complete report, and never old files beside new ones.
// Only a folder that is empty or an earlier report is ever replaced.
class staged_folder {
public:
    static constexpr const char* marker = ".sloop-report";

    staged_folder(const std::string& out, interruption* watch) : watch_(watch) {
        namespace fs = std::filesystem;
        std::error_code ec;
        fs::path dest = fs::absolute(fs::path(out), ec).lexically_normal();
        if (ec) throw usage_error("--out '" + out + "': " + ec.message());
        if (!dest.has_filename()) dest = dest.parent_path();
        if (fs::is_symlink(dest, ec)) {
            const auto target = fs::canonical(dest, ec);  // replace the folder the link names, keep the link
            if (!ec) dest = target;
        }
        if (!dest.has_filename() || dest == dest.root_path())
            throw usage_error("--out '" + out + "': the folder cannot be the root of the file system");
        dest_ = dest;
        const auto st = fs::status(dest, ec);
        if (fs::exists(st)) {
            if (fs::is_regular_file(st)) throw usage_error("--out '" + out + "' is a file, not a folder");
            if (!fs::is_directory(st)) throw usage_error("--out '" + out + "' exists and is not a folder");
            if (!replaceable(dest))
                throw usage_error("--out '" + out + "' is a folder that holds other files than a sloop report "
                                  "(no " + std::string(marker) + " in it); choose a new or an empty folder");
        }
        const fs::path parent = dest.parent_path();
        fs::create_directories(parent, ec);
        if (ec) throw usage_error("--out '" + out + "': cannot create '" + parent.string() + "': " + ec.message());
        std::random_device rd;
        for (int attempt = 0; attempt < 16; ++attempt) {
            const fs::path p = sibling("tmp", rd());
            if (fs::create_directory(p, ec)) {
                path_ = p;
                break;
            }
            if (ec) throw usage_error("--out '" + out + "': cannot write in '" + parent.string() + "': " + ec.message());
        }
        if (path_.empty()) throw usage_error("--out '" + out + "': cannot create a temporary folder beside it");
        std::ofstream m(path_ / marker);
        m << "A report of sloop_paper_reproduction: a run with --out naming this folder replaces it whole.\n";
        m.close();
        if (!m) {
            discard();
            throw usage_error("--out '" + out + "': cannot write in '" + parent.string() + "'");
        }
        // The watcher thread only reads path_ (the main thread may be reading
        // it too) and ends the process right after.
        if (watch_) watch_->on_signal([this] { remove_tree(); });
    }
    staged_folder(const staged_folder&) = delete;
    staged_folder& operator=(const staged_folder&) = delete;
    ~staged_folder() {
        std::unique_lock<std::mutex> lock;
        if (watch_) lock = watch_->hold();
        discard();
        if (watch_) watch_->clear_cleanup(lock);
    }

    // Where the stages write.
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    [[nodiscard]] const std::filesystem::path& destination() const { return dest_; }

    // Moves the staged folder to --out, replacing an earlier report in one
    // step where the system can (renameat2 RENAME_EXCHANGE), in two renames
    // otherwise. No signal interrupts it half-way.
    void commit() {
        namespace fs = std::filesystem;
        std::unique_lock<std::mutex> lock;
        if (watch_) lock = watch_->hold();
        std::error_code ec;
        const auto fail = [&](const std::string& what) {
            throw usage_error("--out '" + dest_.string() + "': " + what + ": " + ec.message());
        };
        if (!fs::exists(dest_, ec)) {
            fs::rename(path_, dest_, ec);
            if (ec) fail("cannot move the report into place");
        } else {
            if (!fs::is_directory(dest_) || !replaceable(dest_))
                throw usage_error("--out '" + dest_.string() + "' changed during the run and is no longer a report folder");
            bool swapped = false;
#ifdef RENAME_EXCHANGE
            swapped = renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, dest_.c_str(), RENAME_EXCHANGE) == 0;
#endif
            if (swapped) {
                std::swap(path_, old_);  // the old report now sits at the temporary name
            } else {
                std::random_device rd;
                old_ = sibling("old", rd());
                fs::rename(dest_, old_, ec);
                if (ec) {
                    old_.clear();
                    fail("cannot move the earlier report aside");
                }
                fs::rename(path_, dest_, ec);
                if (ec) {
                    std::error_code back;
                    fs::rename(old_, dest_, back);
                    old_.clear();
                    fail("cannot move the report into place");
                }
            }
            fs::remove_all(old_, ec);
            old_.clear();
        }
        path_.clear();
        if (watch_) watch_->clear_cleanup(lock);
    }

    // Removes the staged folder (an interrupted or failed run).
    void discard() noexcept {
        remove_tree();
        path_.clear();
    }

private:
    void remove_tree() const noexcept {
        if (path_.empty()) return;
        std::error_code ec;
        for (int attempt = 0; attempt < 5; ++attempt) {  // a child may still be adding files
            std::filesystem::remove_all(path_, ec);
            if (!ec) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }

    // Empty, or written by this program (its marker), or an earlier report
    // from before the marker existed (report.md and the experiment's CSV).
    static bool replaceable(const std::filesystem::path& dir) {
        namespace fs = std::filesystem;
        std::error_code ec;
        if (fs::is_empty(dir, ec) && !ec) return true;
        if (fs::is_regular_file(dir / marker, ec)) return true;
        return fs::is_regular_file(dir / "report.md", ec) && fs::is_regular_file(dir / "experiment.csv", ec);
    }
    [[nodiscard]] std::filesystem::path sibling(const char* kind, unsigned int salt) const {
        char b[64];
        std::snprintf(b, sizeof b, ".%s-%ld-%08x", kind, static_cast<long>(getpid()), salt);
        return dest_.parent_path() / ("." + dest_.filename().string() + b);
    }

    interruption* watch_ = nullptr;
    std::filesystem::path dest_, path_, old_;
};

}  // namespace paper
